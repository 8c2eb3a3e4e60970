#include "report/figure_files.h"

namespace hydroservo {

bool IsCompletePng(std::string_view bytes) {
  constexpr std::string_view kSignature{"\x89PNG\r\n\x1a\n", 8};
  // IEND: length 0, the type, its CRC.
  constexpr std::string_view kEnd{"\0\0\0\0IEND\xae\x42\x60\x82", 12};
  return bytes.size() >= kSignature.size() + kEnd.size() && bytes.starts_with(kSignature) &&
         bytes.ends_with(kEnd);
}

bool IsCompleteSvg(std::string_view text) {
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  if (last == std::string_view::npos) return false;
  return text.find("<svg") != std::string_view::npos &&
         text.substr(0, last + 1).ends_with("</svg>");
}

}  // namespace hydroservo
