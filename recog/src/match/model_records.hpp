#pragma once
// The pieces every trained-model file (.lfm) is made of, shared by the model files of the
// main stage (model_file.cpp) and the object database (database/object_database_file.cpp):
// the checked 64-byte header and the records that more than one kind holds (a sparse colour
// histogram, a training feature). The layouts are documented in model_file.hpp and
// object_database.hpp; readers check every value before it is used.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "lfr/platform/byte_io.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/match/model_file.hpp"
#include "lfr/recog/prestage/colour_histogram.hpp"

namespace lfr::recog::detail {

inline constexpr std::size_t kModelHeaderBytes = 64;
inline constexpr std::size_t kFeatureRecordBytes = 172;
// Far beyond any real model, small enough that counts times sizes cannot overflow.
inline constexpr std::uint32_t kMaxModelRecords = 1U << 24;
// Finite bounds for what any real image or object can hold.
inline constexpr float kMaxPixels = 1e6f;
inline constexpr float kMaxMetres = 1e6f;

struct ModelHeader {
  std::uint32_t version = 0;
  std::uint32_t kind = 0;
  std::uint64_t payload_bytes = 0;
  std::uint32_t payload_crc = 0;
  std::uint32_t records = 0;  // kind-specific counts (see model_file.hpp)
  std::uint32_t nodes = 0;
};

// The file: header then payload.
[[nodiscard]] std::string with_model_header(ModelKind kind, std::uint32_t records,
                                            std::uint32_t nodes, const std::string& payload);
// The header, checked (magic, checksums, version, kind, counts, payload size); `payload`
// receives the bytes it covers.
expected<ModelHeader, Error> read_model_header(std::span<const std::byte> bytes,
                                               std::span<const std::byte>& payload) noexcept;

// Finite and within `limit` in magnitude.
[[nodiscard]] bool plausible(float v, float limit) noexcept;

// u16 bins used, u16 zero, then per bin u16 index (ascending, < 512), u16 zero, f32 square
// root of its share (0 .. 1].
void write_histogram(ByteAppender& w, const ColourHistogram& h);
[[nodiscard]] bool read_histogram(ByteReader& r, ColourHistogram& h) noexcept;

// u16 class id, u16 view id, u16 yaw, u8 has point, u8 zero, f32 x, y, sigma, orientation,
// response, i16 octave, i16 level, f32 point x, y, z, the 128 descriptor bytes.
void write_feature(ByteAppender& w, const DescriptorDatabase& database, std::size_t entry);
[[nodiscard]] bool read_feature(ByteReader& r, TrainingFeature& f) noexcept;

}  // namespace lfr::recog::detail
