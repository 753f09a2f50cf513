// Key: the name of a node in the graph, a layer plus an index packed into 64 bits, printed as "x12", "p3", "r1".
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace strata {

// The layers of the scene graph; the character is the key's printed prefix.
enum class Layer : char {
  Pose = 'x',
  Landmark = 'l',
  Plane = 'p',
  Object = 'o',
  Room = 'r',
  Floor = 'f',
  Building = 'b',
};

class Key {
 public:
  static constexpr std::uint64_t kMaxIndex = (std::uint64_t{1} << 56) - 1;

  // Throws InvalidArgument when index exceeds kMaxIndex.
  Key(Layer layer, std::uint64_t index);

  Layer layer() const { return static_cast<Layer>(static_cast<char>(raw_ >> 56)); }
  std::uint64_t index() const { return raw_ & kMaxIndex; }
  std::uint64_t raw() const { return raw_; }

  // "x12" for Key(Layer::Pose, 12).
  std::string toString() const;
  // Inverse of toString(); throws InvalidArgument on text that is not a key.
  static Key parse(const std::string& text);
  static Key fromRaw(std::uint64_t raw);

  friend bool operator==(Key a, Key b) { return a.raw_ == b.raw_; }
  friend bool operator!=(Key a, Key b) { return a.raw_ != b.raw_; }
  friend bool operator<(Key a, Key b) { return a.raw_ < b.raw_; }

 private:
  explicit Key(std::uint64_t raw) : raw_(raw) {}
  std::uint64_t raw_;
};

std::ostream& operator<<(std::ostream& os, Key key);

// Shorthands in the style of GTSAM's symbol_shorthand: X(3) is the keyframe pose 3.
inline Key X(std::uint64_t i) { return Key(Layer::Pose, i); }
inline Key L(std::uint64_t i) { return Key(Layer::Landmark, i); }
inline Key P(std::uint64_t i) { return Key(Layer::Plane, i); }
inline Key O(std::uint64_t i) { return Key(Layer::Object, i); }
inline Key R(std::uint64_t i) { return Key(Layer::Room, i); }
inline Key F(std::uint64_t i) { return Key(Layer::Floor, i); }

}  // namespace strata

template <>
struct std::hash<strata::Key> {
  std::size_t operator()(strata::Key key) const noexcept { return std::hash<std::uint64_t>()(key.raw()); }
};
