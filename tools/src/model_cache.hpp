#pragma once
// Light fields and object databases made once and kept in a cache folder, for commands that
// evaluate on meshes (lfr eval pose): a light field per (mesh file, its size and time,
// cameras, resolution), a database per (light fields' identities, views, view size). A
// cached file is used only when it parses; anything else is made again.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lfr/platform/expected.hpp"

namespace lfr::tools {

// A folder's entries, sorted (none when it cannot be read).
[[nodiscard]] std::vector<std::filesystem::path> sorted_entries(
    const std::filesystem::path& folder);

// Every mesh named by `specs`: files as given; a folder's *.obj and *.ply, and the first of
// those in each of its sub-folders (one object per folder, as ../shared/data/models holds).
// Sorted, for a stable class order. Errors: nothing found, a path that does not exist.
expected<std::vector<std::string>, std::string> find_models(const std::vector<std::string>& specs);

// The object's name for a mesh: its folder's name when it is the folder's only model, else
// its file stem.
[[nodiscard]] std::string model_name(const std::string& path);

// The light field of `model` (acquired raw at `cameras` and `resolution` if not cached).
expected<std::string, std::string> cached_light_field(const std::string& model,
                                                      std::uint32_t cameras,
                                                      std::uint32_t resolution,
                                                      const std::string& cache_dir);

// The database trained from `light_fields` (in that order) with `views` viewpoints.
expected<std::string, std::string> cached_database(const std::vector<std::string>& light_fields,
                                                   std::uint32_t views, std::uint32_t view_size,
                                                   const std::string& cache_dir);

}  // namespace lfr::tools
