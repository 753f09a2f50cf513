#include "strata/core/key.h"

#include <algorithm>
#include <cctype>
#include <ostream>

#include "strata/core/errors.h"

namespace strata {
namespace {

bool isLayerCharacter(char c) {
  switch (c) {
    case 'x':
    case 'l':
    case 'p':
    case 'o':
    case 'r':
    case 'f':
    case 'b': return true;
    default: return false;
  }
}

}  // namespace

Key::Key(Layer layer, std::uint64_t index) : raw_(0) {
  if (index > kMaxIndex) throw InvalidArgument("key index " + std::to_string(index) + " exceeds 2^56-1");
  raw_ = (static_cast<std::uint64_t>(static_cast<unsigned char>(layer)) << 56) | index;
}

Key Key::fromRaw(std::uint64_t raw) {
  const char c = static_cast<char>(raw >> 56);
  if (!isLayerCharacter(c)) throw InvalidArgument("raw value " + std::to_string(raw) + " is not a key");
  return Key(raw);
}

std::string Key::toString() const { return std::string(1, static_cast<char>(layer())) + std::to_string(index()); }

Key Key::parse(const std::string& text) {
  const bool digits_follow = text.size() >= 2 && text.size() <= 18 &&
                             std::all_of(text.begin() + 1, text.end(), [](unsigned char c) { return std::isdigit(c); });
  if (!digits_follow || !isLayerCharacter(text[0])) {
    throw InvalidArgument("'" + text + "' is not a key (expected a layer letter x,l,p,o,r,f,b and an index)");
  }
  return Key(static_cast<Layer>(text[0]), std::stoull(text.substr(1)));
}

std::ostream& operator<<(std::ostream& os, Key key) { return os << key.toString(); }

}  // namespace strata
