#include "io/png_idat.h"

#include <zlib.h>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <thread>

namespace sc::io {
namespace {

struct Part {
  std::vector<std::uint8_t> deflated;
  uLong adler = 1;
  std::size_t length = 0; // filtered bytes in
};

// Rows [y0, y1) up-filtered (filter byte 2, then each byte less the one above it, mod 256) and
// deflated raw, ending with a sync flush, or with the final block where `last`.
void deflatePart(const std::uint8_t* rows, std::size_t stride, int y0, int y1, int level, bool last, Part& part) {
  std::vector<std::uint8_t> filtered(static_cast<std::size_t>(y1 - y0) * (stride + 1));
  for (int y = y0; y < y1; ++y) {
    std::uint8_t* out = filtered.data() + static_cast<std::size_t>(y - y0) * (stride + 1);
    const std::uint8_t* row = rows + static_cast<std::size_t>(y) * stride;
    out[0] = 2;
    if (y == 0) {
      std::copy(row, row + stride, out + 1);
      continue;
    }
    const std::uint8_t* above = row - stride;
    for (std::size_t x = 0; x < stride; ++x) out[1 + x] = static_cast<std::uint8_t>(row[x] - above[x]);
  }
  part.length = filtered.size();
  part.adler = adler32(1, filtered.data(), static_cast<uInt>(filtered.size()));
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("zlib: deflateInit2 failed");
  // deflateBound covers one stream; the sync flush adds an empty stored block (5 bytes).
  part.deflated.resize(deflateBound(&z, static_cast<uLong>(filtered.size())) + 64);
  z.next_in = filtered.data();
  z.avail_in = static_cast<uInt>(filtered.size());
  z.next_out = part.deflated.data();
  z.avail_out = static_cast<uInt>(part.deflated.size());
  const int flush = last ? Z_FINISH : Z_SYNC_FLUSH;
  const int rc = deflate(&z, flush);
  const bool done = last ? rc == Z_STREAM_END : (rc == Z_OK && z.avail_in == 0 && z.avail_out > 0);
  part.deflated.resize(z.total_out);
  deflateEnd(&z);
  if (!done) throw std::runtime_error("zlib: deflate did not finish");
}

} // namespace

std::vector<std::uint8_t> pngImageData(const std::uint8_t* rows, int width, int height, int channels, int level,
                                       int parts) {
  const std::size_t stride = static_cast<std::size_t>(width) * channels;
  parts = std::clamp(parts, 1, std::max(1, height));
  std::vector<Part> done(static_cast<std::size_t>(parts));
  std::vector<std::thread> threads;
  const auto rowOf = [&](int i) { return static_cast<int>(static_cast<long long>(height) * i / parts); };
  for (int i = 1; i < parts; ++i)
    threads.emplace_back([&, i] {
      deflatePart(rows, stride, rowOf(i), rowOf(i + 1), level, i == parts - 1, done[static_cast<std::size_t>(i)]);
    });
  deflatePart(rows, stride, rowOf(0), rowOf(1), level, parts == 1, done[0]);
  for (std::thread& t : threads) t.join();
  // The zlib header: deflate with a 32 KB window (0x78), the level's class in FLEVEL, and the
  // check bits that make the 16-bit header a multiple of 31 (RFC 1950).
  const int flevel = level <= 1 ? 0 : (level <= 5 ? 1 : (level == 6 ? 2 : 3));
  const unsigned header = 0x7800u | static_cast<unsigned>(flevel) << 6;
  std::vector<std::uint8_t> out{0x78, static_cast<std::uint8_t>((header | (31 - header % 31) % 31) & 0xff)};
  uLong adler = done[0].adler;
  for (std::size_t i = 0; i < done.size(); ++i) {
    out.insert(out.end(), done[i].deflated.begin(), done[i].deflated.end());
    if (i > 0) adler = adler32_combine(adler, done[i].adler, static_cast<z_off_t>(done[i].length));
  }
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(adler >> shift));
  return out;
}

} // namespace sc::io
