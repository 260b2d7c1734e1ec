// Memory and time of reading a large native model: delp1990 with about 600000
// landmarks, 50 MB of YAML, loaded by `sinew info` in a child process so that
// only the load is measured (its own peak RSS, from wait4).
//
//   NativeModelFile   peak_rss_per_file_byte: peak resident memory over the
//                     file size (the target: at most 10; it was 62, 3.1 GB,
//                     with yaml-cpp's YAML::Load tree; 5.4 with the compact
//                     tree), and the wall time of the whole command (144 s
//                     then, about 30 s now: yaml-cpp's scanner is most of it).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

// delp1990 with landmarks added before its groups until the file has `bytes`.
std::string writeLargeModel(size_t bytes) {
    std::ifstream in(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml");
    std::stringstream s;
    s << in.rdbuf();
    const std::string model = s.str();
    const size_t groups = model.find("\ngroups:") + 1;
    std::string text = model.substr(0, groups);
    const char* const segments[] = {"pelvis", "femur_r", "tibia_r", "talus_r", "calcn_r", "toes_r"};
    char line[160];
    for (size_t i = 0; text.size() + model.size() - groups < bytes; ++i) {
        std::snprintf(line, sizeof line, "  - {name: marker_%07zu, segment: %s, location: [%.4f, %.4f, %.4f]}\n", i,
                      segments[i % 6], 0.001 * (i % 97), -0.002 * (i % 89), 0.003 * (i % 13));
        text += line;
    }
    text += model.substr(groups);
    char dir[] = "/tmp/sinew_bench_XXXXXX";
    const std::string file = std::string(::mkdtemp(dir)) + "/large_model.yaml";
    std::ofstream(file) << text;
    return file;
}

// The peak RSS (bytes) of `sinew info file`, or -1.
long peakMemoryOfInfo(const std::string& file) {
    const std::string bin = std::string(SINEW_BIN_DIR) + "/sinew";
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        ::execl(bin.c_str(), bin.c_str(), "info", file.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    struct rusage usage {};
    if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return usage.ru_maxrss * 1024L;
}

void NativeModelFile(benchmark::State& state) {
    static const std::string file = writeLargeModel(50 * 1000 * 1000);
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    const double size = static_cast<double>(in.tellg());
    long peak = 0;
    for (auto _ : state) {
        peak = peakMemoryOfInfo(file);
        if (peak < 0) {
            state.SkipWithError("sinew info failed");
            return;
        }
    }
    state.counters["file_MB"] = size / 1e6;
    state.counters["peak_rss_MB"] = static_cast<double>(peak) / 1e6;
    state.counters["peak_rss_per_file_byte"] = static_cast<double>(peak) / size;
    std::remove(file.c_str());
}

}  // namespace

BENCHMARK(NativeModelFile)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
