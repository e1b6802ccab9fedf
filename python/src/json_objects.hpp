#pragma once
// nlohmann::json as plain Python objects (dict, list, float, int, str,
// bool, None): the records and metadata the C++ writes as JSON.
#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace daf::python {

pybind11::object to_python(const nlohmann::json& j);

}  // namespace daf::python
