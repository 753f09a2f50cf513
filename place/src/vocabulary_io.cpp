#include "strata/place/vocabulary_io.h"

#include <cstring>
#include <fstream>

#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

constexpr char kMagic[8] = {'S', 'T', 'R', 'A', 'T', 'A', 'V', 'B'};

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void putBytes(std::string& out, const void* data, std::size_t n) { out.append(static_cast<const char*>(data), n); }

// Reads from the loaded file, failing with the file's name when it runs out.
class Cursor {
 public:
  Cursor(const std::string& data, const std::string& path) : data_(data), path_(path) {}
  void read(void* to, std::size_t n, const char* what) {
    if (n > data_.size() - at_) throw ParseError(path_, 0, std::string("truncated: the file ends in the ") + what);
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy may not be given even for 0 bytes
    std::memcpy(to, data_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  T get(const char* what) {
    T v;
    read(&v, sizeof v, what);
    return v;
  }
  std::size_t position() const { return at_; }

 private:
  const std::string& data_;
  const std::string& path_;
  std::size_t at_ = 0;
};

}  // namespace

// FNV-1a over 8-byte little-endian words (then the tail bytes): eight times fewer steps than byte-wise, which keeps
// checking a 100,000-word file within the load budget.
std::uint64_t vocabularyChecksum(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, data + i, 8);
    h = (h ^ word) * 1099511628211ULL;
  }
  for (; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ULL;
  return h;
}

void saveVocabulary(const Vocabulary& v, const std::string& path) {
  const std::uint32_t words = static_cast<std::uint32_t>(v.words.rows()),
                      dim = static_cast<std::uint32_t>(v.words.cols());
  if (v.idf.size() != words || v.graph.nodes() != static_cast<int>(words)) {
    throw InvalidArgument("saveVocabulary: idf and graph must have one entry per word");
  }
  std::string out;
  putBytes(out, kMagic, sizeof kMagic);
  put(out, static_cast<std::uint32_t>(kVocabularyFormatVersion));
  put(out, words);
  put(out, dim);
  put(out, static_cast<std::uint32_t>(v.graph.k));
  put(out, static_cast<std::uint64_t>(v.graph.neighbours.size()));
  put(out, static_cast<std::uint32_t>(v.kind));
  if (v.kind == DescriptorKind::Binary) {
    const std::vector<std::uint8_t> packed = packBits(v.words);
    putBytes(out, packed.data(), packed.size());
  } else {
    putBytes(out, v.words.data(), sizeof(float) * words * dim);
  }
  putBytes(out, v.idf.data(), sizeof(float) * words);
  putBytes(out, v.graph.offsets.data(), sizeof(int) * v.graph.offsets.size());
  putBytes(out, v.graph.neighbours.data(), sizeof(int) * v.graph.neighbours.size());
  put(out, vocabularyChecksum(out.data(), out.size()));
  writeFileAtomically(path, [&](std::ostream& o) { o.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

Vocabulary loadVocabulary(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError("cannot open " + path);
  std::string data(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  if (!in.read(data.data(), static_cast<std::streamsize>(data.size()))) throw IoError("cannot read " + path);
  Cursor c(data, path);
  char magic[8];
  c.read(magic, sizeof magic, "header");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) throw ParseError(path, 0, "not a Strata vocabulary (bad magic)");
  const auto version = c.get<std::uint32_t>("header");
  if (version < 1 || version > kVocabularyFormatVersion) {
    throw ParseError(path, 0,
                     "vocabulary format version " + std::to_string(version) +
                         " is not supported (this build reads up to " + std::to_string(kVocabularyFormatVersion) + ")");
  }
  const auto words = c.get<std::uint32_t>("header"), dim = c.get<std::uint32_t>("header"),
             k = c.get<std::uint32_t>("header");
  const auto edges = c.get<std::uint64_t>("header");
  const auto kind = version >= 2 ? c.get<std::uint32_t>("header") : 0u;
  if (kind > 1)
    throw ParseError(path, 0, "descriptor kind " + std::to_string(kind) + " is not known (0 float, 1 binary)");
  const bool binary = kind == 1;
  if (binary && dim % 8 != 0)
    throw ParseError(path, 0, "binary words of " + std::to_string(dim) + " bits are not whole bytes");
  // Each count is bounded by the file's size before it is multiplied, so that no product wraps around (a header
  // whose sizes wrap to the file's size would pass and then ask for an allocation of exabytes).
  const std::uint64_t size = data.size(), word_size = binary ? dim / 8 : 4ull * dim;
  const bool fits = words > 0 && dim > 0 && word_size <= size / words && edges <= size / 4;
  const std::uint64_t word_bytes = fits ? words * word_size : 0;
  if (!fits || c.position() + word_bytes + 4ull * words + 4ull * (words + 1ull) + 4ull * edges + 8 != size) {
    throw ParseError(path, 0,
                     "sizes in the header (" + std::to_string(words) + " words of " + std::to_string(dim) +
                         " dimensions, " + std::to_string(edges) + " edges) disagree with the file's " +
                         std::to_string(data.size()) + " bytes (truncated or corrupted)");
  }
  if (vocabularyChecksum(data.data(), data.size() - 8) != [&] {
        std::uint64_t stored;
        std::memcpy(&stored, data.data() + data.size() - 8, 8);
        return stored;
      }()) {
    throw ParseError(path, 0, "checksum mismatch (corrupted)");
  }
  Vocabulary v;
  v.kind = binary ? DescriptorKind::Binary : DescriptorKind::Float;
  if (binary) {
    std::vector<std::uint8_t> packed(word_bytes);
    c.read(packed.data(), word_bytes, "words");
    v.words = unpackBits(packed.data(), words, static_cast<int>(dim / 8));
  } else {
    v.words.resize(words, dim);
    c.read(v.words.data(), word_bytes, "words");
  }
  v.idf.resize(words);
  c.read(v.idf.data(), 4ull * words, "idf weights");
  v.graph.k = static_cast<int>(k);
  v.graph.offsets.resize(words + 1ull);
  c.read(v.graph.offsets.data(), 4ull * (words + 1ull), "graph offsets");
  v.graph.neighbours.resize(edges);
  c.read(v.graph.neighbours.data(), 4ull * edges, "graph neighbours");
  if (v.graph.offsets.front() != 0 || static_cast<std::uint64_t>(v.graph.offsets.back()) != edges) {
    throw ParseError(path, 0, "graph offsets do not span the neighbour list");
  }
  for (std::uint32_t i = 0; i < words; ++i) {
    if (v.graph.offsets[i] > v.graph.offsets[i + 1])
      throw ParseError(path, 0, "graph offsets decrease at word " + std::to_string(i));
  }
  for (int j : v.graph.neighbours) {
    if (j < 0 || static_cast<std::uint32_t>(j) >= words)
      throw ParseError(path, 0, "graph neighbour " + std::to_string(j) + " is out of range");
  }
  return v;
}

}  // namespace strata
