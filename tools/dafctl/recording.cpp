#include "recording.hpp"

#include "bag_file.hpp"
#include "mcap_file.hpp"

namespace daf::bag {

Format format_named(const std::string& name) {
  if (name == "sqlite") return Format::sqlite;
  if (name == "mcap") return Format::mcap;
  throw BagError("unknown recording format '" + name + "' (sqlite or mcap)");
}

std::unique_ptr<Writer> create_recording(const std::string& path, Format format,
                                         std::function<std::string(const std::string& type)> schema_of) {
  if (format == Format::mcap) return std::make_unique<McapWriter>(path, std::move(schema_of));
  return std::make_unique<BagWriter>(path);
}

std::unique_ptr<Reader> open_recording(const std::string& path) {
  if (is_mcap(path)) return std::make_unique<McapReader>(path);
  return std::make_unique<BagReader>(path);
}

}  // namespace daf::bag
