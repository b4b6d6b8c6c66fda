// Small text helpers shared by the library's error messages.
#pragma once

#include <sstream>
#include <string>

namespace raycaster::detail {

// A double with all 17 significant digits, so a message shows the exact value given.
inline std::string format_double(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

}  // namespace raycaster::detail
