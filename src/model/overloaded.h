#pragma once
// One visitor from several lambdas, for std::visit over a kind variant: a kind without its own
// lambda (and no generic one) fails to compile, where a get_if chain would fall through to a
// branch that assumes "the other kind".

namespace hydroservo {

/// std::visit(Overloaded{[](const A&) {...}, [](const B&) {...}}, v).
template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace hydroservo
