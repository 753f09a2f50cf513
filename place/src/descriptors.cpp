#include "strata/place/descriptors.h"

#include <cstdint>
#include <cstring>
#include <fstream>

#include "strata/core/errors.h"

namespace strata {
namespace {

// Reads records of (int32 d, d values of 4 bytes); calls add(values) per record.
template <class Add>
void readVecs(const std::string& path, Add add) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path);
  std::int32_t first = -1;
  std::size_t record = 0;
  std::vector<char> buffer;
  for (;;) {
    std::int32_t d = 0;
    in.read(reinterpret_cast<char*>(&d), sizeof d);
    if (in.gcount() == 0) break;
    ++record;
    if (in.gcount() != sizeof d)
      throw ParseError(path, 0, "record " + std::to_string(record) + ": truncated dimension");
    if (d <= 0 || d > (1 << 20))
      throw ParseError(path, 0,
                       "record " + std::to_string(record) + ": dimension " + std::to_string(d) + " is not valid");
    if (first >= 0 && d != first) {
      throw ParseError(path, 0,
                       "record " + std::to_string(record) + ": dimension " + std::to_string(d) +
                           " differs from the first record's " + std::to_string(first));
    }
    first = d;
    buffer.resize(4 * static_cast<std::size_t>(d));
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (static_cast<std::size_t>(in.gcount()) != buffer.size())
      throw ParseError(path, 0, "record " + std::to_string(record) + ": truncated");
    add(buffer.data(), d);
  }
  if (record == 0) throw ParseError(path, 0, "no records");
}

}  // namespace

Descriptors readFvecs(const std::string& path) {
  std::vector<float> values;
  int dimension = 0;
  readVecs(path, [&](const char* data, int d) {
    dimension = d;
    const std::size_t at = values.size();
    values.resize(at + d);
    std::memcpy(values.data() + at, data, 4 * static_cast<std::size_t>(d));
  });
  Descriptors out(static_cast<Eigen::Index>(values.size() / dimension), dimension);
  std::memcpy(out.data(), values.data(), values.size() * sizeof(float));
  return out;
}

std::vector<std::vector<int>> readIvecs(const std::string& path) {
  std::vector<std::vector<int>> out;
  readVecs(path, [&](const char* data, int d) {
    std::vector<int> row(d);
    std::memcpy(row.data(), data, 4 * static_cast<std::size_t>(d));
    out.push_back(std::move(row));
  });
  return out;
}

Descriptors stackRows(const std::vector<const Descriptors*>& parts) {
  Eigen::Index rows = 0, dimension = parts.empty() ? 0 : parts.front()->cols();
  for (const Descriptors* p : parts) {
    if (p->cols() != dimension) throw InvalidArgument("stackRows: descriptors of different dimensions");
    rows += p->rows();
  }
  Descriptors out(rows, dimension);
  Eigen::Index at = 0;
  for (const Descriptors* p : parts) {
    out.middleRows(at, p->rows()) = *p;
    at += p->rows();
  }
  return out;
}

}  // namespace strata
