// libFuzzer target: PNG bytes -> decode_png, the scene loader's whole path from
// bytes to an Image (signature and header checks, libspng, conversion to RGB).
//
// Besides "no crash, no sanitizer report", it checks what decode_png promises:
// it either throws std::invalid_argument (bad input) or std::bad_alloc, or
// returns a non-empty image within the pixel limit, which then survives an
// encode/decode round trip unchanged. Any other exception escapes and libFuzzer
// reports it as a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <span>
#include <stdexcept>
#include <string>

#include "raycaster/png.hpp"

namespace {

// Small enough that every input decodes in milliseconds; the limit check itself
// is exercised by headers that claim more.
constexpr std::int64_t kFuzzMaxPixels = std::int64_t{1} << 18;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace raycaster;
    Image image;
    try {
        image = decode_png(std::span<const std::uint8_t>(data, size), "fuzz.png", kFuzzMaxPixels);
    } catch (const std::invalid_argument&) {
        return 0;
    } catch (const std::bad_alloc&) {
        return 0;
    }
    if (image.empty() || std::int64_t{image.width()} * image.height() > kFuzzMaxPixels) std::abort();
    const std::string png = encode_png(image);
    const Image again = decode_png(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(png.data()), png.size()), "again.png",
        kFuzzMaxPixels);
    if (!(again == image)) std::abort();
    return 0;
}
