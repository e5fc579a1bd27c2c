#pragma once
// Trained pre-stage models as files (.lfm): the paper's forest (its trees' nodes) or the
// improved pre-stage (its training views' sparse histograms, from which load re-trains the
// model exactly). Little-endian, versioned and checksummed like every lfr file:
//
//   header, 64 bytes: magic "LFRMODEL", u32 version (1), u32 kind (1 forest, 2 histogram
//     views), u64 payload bytes, u32 payload CRC32C, u32 record count (trees or views),
//     u32 nodes (forest: all trees'; views: 0), 24 zero bytes, u32 CRC32C of the 60 bytes before;
//   forest payload: per tree a u32 node count, then per node 3 x f32 centre, i32 left,
//     i32 right, u16 class id, u16 zero (24 bytes);
//   views payload: per view u16 class id, u16 yaw, u16 bins used, u16 zero, then per bin
//     u16 index (ascending, < 512), u16 zero, f32 square root of its share (0 .. 1].
//
// parse_*() check every count, size, index and value before use and say what is wrong;
// any input gives an error value, never a crash (fuzz target tests/fuzz/model_file_fuzz).

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/histogram_prestage.hpp"
#include "lfr/recog/paper_forest.hpp"

namespace lfr::recog {

enum class ModelKind : std::uint32_t { paper_forest = 1, histogram_views = 2 };

inline constexpr std::uint32_t kModelFileVersion = 1;

[[nodiscard]] std::string serialise_forest(const PaperForest& forest);
[[nodiscard]] std::string serialise_views(std::span<const TrainingView> views);

// What a file holds, from its header alone (checked, checksum included).
expected<ModelKind, Error> model_kind(std::span<const std::byte> bytes) noexcept;
expected<PaperForest, Error> parse_forest(std::span<const std::byte> bytes);
expected<std::vector<TrainingView>, Error> parse_views(std::span<const std::byte> bytes);

}  // namespace lfr::recog
