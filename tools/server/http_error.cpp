#include "http_error.h"

#include <cmath>

namespace sinew::server {

namespace {
// No request of the API nests deeper than a path point's location in a path in a body (4 levels).
// Deeper values are refused while parsing, before they exist: nlohmann's parser is iterative, but
// dump() and comparisons recurse, and 400 000 nested brackets fit in the 1 MiB cap.
constexpr int kMaxDepth = 16;

// What a wrong value was, for a message: its type, and a scalar's text cut to a readable length
// (never the dump of a whole array or object, which may be large or deep).
std::string describe(const Json& value) {
    if (value.is_object()) return "an object";
    if (value.is_array()) return "an array";
    std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (text.size() > 40) text = text.substr(0, 40) + "...";
    return std::string(value.type_name()) + " " + text;
}
}  // namespace

Json parseBody(const std::string& body) {
    Json j;
    try {
        j = Json::parse(body.empty() ? std::string("{}") : body, [](int depth, Json::parse_event_t, Json&) {
            if (depth > kMaxDepth)
                throw badRequest("the request body nests deeper than " + std::to_string(kMaxDepth) + " levels");
            return true;
        });
    } catch (const Json::exception& e) {
        throw badRequest(std::string("malformed JSON body: ") + e.what());
    }
    if (!j.is_object()) throw badRequest("the request body must be a JSON object");
    return j;
}

const Json& requireField(const Json& object, const char* key, const std::string& what) {
    auto it = object.find(key);
    if (it == object.end()) throw badRequest(what + ": missing field '" + key + "'");
    return *it;
}

double toFiniteNumber(const Json& value, const std::string& what) {
    if (!value.is_number()) throw badRequest(what + ": expected a number, got " + describe(value));
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw badRequest(what + ": must be finite");
    return v;
}

std::string toText(const Json& value, const std::string& what) {
    if (!value.is_string()) throw badRequest(what + ": expected a string, got " + describe(value));
    return value.get<std::string>();
}

int toInteger(const Json& value, const std::string& what) {
    if (!value.is_number_integer() && !value.is_number_unsigned())
        throw badRequest(what + ": expected an integer, got " + describe(value));
    const auto v = value.get<long long>();
    if (v < -1000000000LL || v > 1000000000LL) throw badRequest(what + ": out of range");
    return static_cast<int>(v);
}

bool toBool(const Json& value, const std::string& what) {
    if (!value.is_boolean()) throw badRequest(what + ": expected true or false, got " + describe(value));
    return value.get<bool>();
}

std::vector<double> toNumberArray(const Json& value, const std::string& what) {
    if (!value.is_array()) throw badRequest(what + ": expected an array of numbers");
    std::vector<double> out;
    out.reserve(value.size());
    for (size_t i = 0; i < value.size(); ++i)
        out.push_back(toFiniteNumber(value[i], what + "[" + std::to_string(i) + "]"));
    return out;
}

void checkKeys(const Json& object, std::initializer_list<const char*> allowed, const std::string& what) {
    for (auto it = object.begin(); it != object.end(); ++it) {
        bool known = false;
        for (const char* a : allowed) known = known || it.key() == a;
        if (!known) {
            std::string list;
            for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            throw badRequest(what + ": unknown field '" + it.key().substr(0, 100) + "' (expected " + list + ")");
        }
    }
}

}  // namespace sinew::server
