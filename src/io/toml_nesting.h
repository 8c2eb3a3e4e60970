#pragma once
// A bound on how deep a TOML document nests, checked on its text before toml++ parses it: the
// library builds one table per part of a dotted key and frees them recursively, so a key of
// 100,000 parts overflows the stack.

#include <string>
#include <string_view>

namespace hydroservo {

/// The deepest a scenario nests is [controller] pid.gains = {...}: this leaves room for any.
inline constexpr int kMaxTomlNesting = 32;

/// @throws ScenarioError "FILE:LINE: ..." at the first key with more than kMaxTomlNesting parts
///         (dotted, or in a [table] header), or the first inline table or array nested deeper.
void CheckTomlNesting(std::string_view text, const std::string& file);

}  // namespace hydroservo
