#pragma once
// The glTF 2.0 schema rules the loader relies on, checked on the JSON before tinygltf sees it.
// tinygltf reads a property of the wrong type as absent and a negative index as "none", so a file
// with `"bufferView": -2`, `"asset": 1` or `"count": 1.5` would otherwise load as something else.
// Internal to the glTF loader.

#include <string>

#include <nlohmann/json.hpp>

#include "framegraph/core/diagnostics.hpp"

namespace fg::scene::detail {

/// At most this many schema errors are listed for one file; one more line says how many were left.
inline constexpr int kMaxSchemaErrors = 20;

/// Checks `doc` (a whole glTF's JSON) against the glTF 2.0 schema for every property the loader
/// or tinygltf reads: each must have its type (object, array, string, number, boolean), counts
/// and offsets are integers of at least their minimum, indices are integers naming an element
/// that exists, and required properties are present. A file that is not glTF 2.0 (asset.version,
/// or glTF 1.0's id-keyed objects) is one error saying so. Each error names the field and its JSON
/// location (a JSON pointer such as /accessors/0/bufferView). True when nothing was wrong.
bool check_gltf_schema(const nlohmann::json& doc, const std::string& path, Diagnostics& diags);

}  // namespace fg::scene::detail
