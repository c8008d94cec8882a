#include "framegraph/scene/detail/gltf_files.hpp"

#include "framegraph/core/read.hpp"
#include "framegraph/core/text.hpp"

namespace fg::scene::detail {

namespace {

// tinygltf decodes `%XX` and `+` in a URI before it joins it to the base (dlib::urldecode); the
// same decoding here finds the byteLength it will ask for.
std::string url_decode(const std::string& s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;  // as tinygltf's from_hex
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      out += static_cast<char>((hex(s[i + 1]) << 4) | hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool inside(const std::filesystem::path& root, const std::filesystem::path& p) {
  std::error_code ec;
  // Absolute first: weakly_canonical leaves a relative path that does not exist relative, and it
  // would then never compare equal to the root's prefix.
  const auto real = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  if (ec) return false;
  auto r = root.begin();
  auto q = real.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == real.end() || *q != *r) return false;
  return true;
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

std::string data_uri_problem(const std::string& uri) {
  return "URI " + quote(uri) +
         " is a data URI this loader cannot decode (base64 data URIs of application/octet-stream, "
         "application/gltf-buffer, image/png, image/jpeg, image/bmp and image/gif are read)";
}

// Reads the first `want` bytes of the regular file at `path`; empty on success, else why not.
std::string read_prefix(const std::string& path, std::uint64_t want, std::vector<unsigned char>& out) {
  const RegularFile f(path);
  if (!f.ok()) return f.problem();
  if (want > kMaxGltfBufferBytes)
    return "the buffer's byteLength of " + std::to_string(want) + " is over the limit of " +
           std::to_string(kMaxGltfBufferBytes) + " bytes for one buffer";
  if (f.size() < want)
    return "the file is " + std::to_string(f.size()) + " bytes, shorter than the buffer's byteLength of " +
           std::to_string(want);
  out.resize(static_cast<std::size_t>(want));
  if (!f.read_at(out.data(), out.size(), 0)) return "the file shrank or could not be read while being read";
  return {};
}

bool confined_exists(const std::string& path, void* user) {
  const auto& f = *static_cast<const GltfFiles*>(user);
  // tinygltf also looks in the working directory ("./uri"): only the model's own base counts.
  if (!f.base.empty() && path.rfind(f.base, 0) != 0) return false;
  // A data URI tinygltf did not decode, a file outside the root or one that is not a regular
  // file "exists", so that the read below says why it is refused.
  if (f.nothing || is_data_uri(f.uri_of(path)) || !inside(f.root, path)) return true;
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

std::string no_expansion(const std::string& path, void*) { return path; }

// Why `path` is not read, or empty when it is (into `out`).
std::string read_confined(GltfFiles& f, const std::string& path, std::vector<unsigned char>& out) {
  const std::string uri = f.uri_of(path);
  if (is_data_uri(uri)) return data_uri_problem(uri);
  if (f.nothing) return "URI " + quote(uri) + " names a file, and this model may read none; refused";
  if (!inside(f.root, path))
    return "URI " + quote(uri) + " leaves the folder the model may read (" + f.root.string() + "); refused";
  if (const auto it = f.buffer_bytes.find(path); it != f.buffer_bytes.end()) {
    const std::string why = read_prefix(path, it->second, out);
    return why.empty() ? why : "URI " + quote(uri) + ": " + why;
  }
  Diagnostics d;
  const auto bytes = read_bounded(path, {kMaxGltfImageFileBytes, "glTF image", ""}, d);
  if (!bytes) return "URI " + quote(uri) + ": " + (d.items().empty() ? "cannot read" : d.items().front().message);
  out.assign(bytes->begin(), bytes->end());
  return {};
}

bool confined_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto& f = *static_cast<GltfFiles*>(user);
  const std::string why = read_confined(f, path, *out);
  if (why.empty()) return true;
  f.failures[f.uri_of(path)] = why;
  if (err) *err += why + "\n";
  out->clear();
  return false;
}

bool no_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed\n";
  return false;
}

}  // namespace

void GltfFiles::expect_buffer(const std::string& uri, std::uint64_t byte_length) {
  if (uri.empty() || is_data_uri(uri)) return;
  std::uint64_t& want = buffer_bytes[base + url_decode(uri)];
  want = std::max(want, byte_length);
}

std::string GltfFiles::failure_for(const std::string& uri) const {
  if (is_data_uri(uri)) return data_uri_problem(uri);
  const auto it = failures.find(url_decode(uri));
  return it == failures.end() ? std::string() : it->second;
}

std::string GltfFiles::uri_of(const std::string& path) const {
  return !base.empty() && path.rfind(base, 0) == 0 ? path.substr(base.size()) : path;
}

tinygltf::FsCallbacks file_callbacks(GltfFiles& files) {
  tinygltf::FsCallbacks fs{};
  fs.FileExists = &confined_exists;
  fs.ExpandFilePath = &no_expansion;
  fs.ReadWholeFile = &confined_read;
  fs.WriteWholeFile = &no_write;
  fs.user_data = &files;
  return fs;
}

std::optional<std::string> read_model(const std::string& path, Diagnostics& diags) {
  return read_bounded(path, {kMaxGltfFileBytes, "glTF scene", "glTF addresses at most 4 GiB in one file"}, diags);
}

}  // namespace fg::scene::detail
