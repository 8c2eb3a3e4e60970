#pragma once
// What a message quotes of the user's input (a field, a key, a table name): at most a line's
// worth, so that a 10 MB field or a file with no line ends does not flood stderr.

#include <cstddef>
#include <string>
#include <string_view>

namespace hydroservo {

/// The most of a quoted input a message shows.
inline constexpr std::size_t kMaxEchoBytes = 60;

/// `text` whole when it is at most kMaxEchoBytes long; else its start, cut at a character
/// boundary, then "... (N bytes)". Control characters (a CR, a tab) show as escapes, "\r".
std::string CutEcho(std::string_view text);

}  // namespace hydroservo
