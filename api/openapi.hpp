// openapi.hpp: the OpenAPI 3.1 document of the api (api/openapi.json, compiled in).
#pragma once

#include <string_view>

namespace gyrorts::api {

std::string_view openapi_document();

}  // namespace gyrorts::api
