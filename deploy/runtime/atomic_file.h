// WriteFileAtomically: a file appears whole or not at all. The bytes go to a temporary file in
// the same folder, which is fsync'ed and renamed over the target; then the folder is fsync'ed
// so the rename itself survives a power cut. Throws std::runtime_error naming the path and the
// failing call (errno text) and leaves no temporary file behind.
#pragma once

#include <filesystem>
#include <string_view>

namespace gw::deploy {

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace gw::deploy
