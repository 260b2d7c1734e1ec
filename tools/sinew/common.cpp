#include "common.h"

#include <iostream>

#include "model/model.h"
#include "plugin/registry.h"
#include "util/model_path.h"

namespace sinew {

std::unique_ptr<Model> loadModel(const std::string& argument, ModelOptions options, bool needMeshes) {
    ModelSpec spec = readModelFile(resolveModelPath(argument));
    const auto missing = needMeshes ? missingMeshes(spec) : std::vector<std::string>{};
    if (!missing.empty()) {
        std::string names;
        for (size_t i = 0; i < missing.size() && i < 4; ++i) names += (i ? ", " : "") + missing[i];
        if (missing.size() > 4) names += ", ...";
        std::cerr << "warning: " << missing.size() << " mesh file(s) not found (" << names
                  << "); put them in the model's geometry/ folder or set SINEW_GEOMETRY_PATH\n";
    }
    return std::make_unique<Model>(std::move(spec), options);
}

}  // namespace sinew
