// Errors a request handler raises, with the HTTP status they answer with.
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sinew::server {

using Json = nlohmann::json;

/// Thrown by handlers; the router turns it into `status` with {"error": what()}.
class HttpError : public std::runtime_error {
public:
    HttpError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
    int status() const { return status_; }

private:
    int status_;
};

inline HttpError badRequest(const std::string& message) { return HttpError(400, message); }
inline HttpError notFound(const std::string& message) { return HttpError(404, message); }

/// The request body as a JSON object; 400 naming the parse error otherwise.
Json parseBody(const std::string& body);

// Typed access to request fields, each a 400 naming `what` when missing or of
// the wrong type. Numbers must be finite.
const Json& requireField(const Json& object, const char* key, const std::string& what);
double toFiniteNumber(const Json& value, const std::string& what);
std::string toText(const Json& value, const std::string& what);
int toInteger(const Json& value, const std::string& what);
bool toBool(const Json& value, const std::string& what);
std::vector<double> toNumberArray(const Json& value, const std::string& what);
/// Rejects keys of `object` not in `allowed` (a misspelt field would otherwise do nothing).
void checkKeys(const Json& object, std::initializer_list<const char*> allowed, const std::string& what);

}  // namespace sinew::server
