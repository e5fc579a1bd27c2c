#pragma once
// Trained models as files (.lfm): the paper's forest (its trees' nodes), the improved
// pre-stage (its training views' sparse histograms, from which load re-trains the model
// exactly) or the main stage's SIFT descriptor database (its training views and features,
// from which load rebuilds the search layout). Little-endian, versioned and checksummed
// like every lfr file:
//
//   header, 64 bytes: magic "LFRMODEL", u32 version (1), u32 kind (1 forest, 2 histogram
//     views, 3 descriptor database, 4 object database), u64 payload bytes, u32 payload
//     CRC32C, u32 record count (trees, views or features; object database: views), u32 nodes
//     (forest: all trees'; views: 0; database: its training views; object database:
//     features), 24 zero bytes, u32 CRC32C of the 60 bytes before;
//   forest payload: per tree a u32 node count, then per node 3 x f32 centre, i32 left,
//     i32 right, u16 class id, u16 zero (24 bytes);
//   views payload: per view u16 class id, u16 yaw, u16 bins used, u16 zero, then per bin
//     u16 index (ascending, < 512), u16 zero, f32 square root of its share (0 .. 1];
//   database payload: per training view u16 class id, u16 view id, f32 width, f32 height
//     (12 bytes); then per feature u16 class id, u16 view id, u16 yaw, u8 has point, u8 zero,
//     f32 x, y, sigma, orientation, response, i16 octave, i16 level, f32 point x, y, z, and
//     the 128 descriptor bytes (172 bytes).
//
// parse_*() check every count, size, index and value before use and say what is wrong;
// any input gives an error value, never a crash (fuzz target tests/fuzz/model_file_fuzz).

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/prestage/paper_forest.hpp"

namespace lfr::recog {

enum class ModelKind : std::uint32_t {
  paper_forest = 1,
  histogram_views = 2,
  descriptor_database = 3,
  object_database = 4  // lfr train's (recog/database/object_database.hpp)
};

inline constexpr std::uint32_t kModelFileVersion = 1;

[[nodiscard]] std::string serialise_forest(const PaperForest& forest);
[[nodiscard]] std::string serialise_views(std::span<const TrainingView> views);
[[nodiscard]] std::string serialise_database(const DescriptorDatabase& database);

// What a file holds, from its header alone (checked, checksum included).
expected<ModelKind, Error> model_kind(std::span<const std::byte> bytes) noexcept;
expected<PaperForest, Error> parse_forest(std::span<const std::byte> bytes);
expected<std::vector<TrainingView>, Error> parse_views(std::span<const std::byte> bytes);
expected<DescriptorDatabase, Error> parse_database(std::span<const std::byte> bytes);

}  // namespace lfr::recog
