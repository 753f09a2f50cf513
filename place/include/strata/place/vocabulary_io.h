// The binary vocabulary format: words, idf weights and the words' graph, read back in milliseconds.
//
// Layout (little-endian): magic "STRATAVB", uint32 version (2), uint32 words, uint32 dimension, uint32 graph k,
// uint64 graph edges, uint32 descriptor kind (0 float, 1 binary); the words: float32[words * dimension], or for
// binary words their bits packed, uint8[words * dimension / 8] (binary_descriptors.h's order); float32 idf[words];
// int32 offsets[words + 1]; int32 neighbours[edges]; uint64 checksum of everything before it (FNV-1a over 8-byte
// words, then the tail bytes). Version 1 (no kind, float words) is still read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/place/vocabulary.h"

namespace strata {

constexpr int kVocabularyFormatVersion = 2;

void saveVocabulary(const Vocabulary& vocabulary, const std::string& path);  // atomic; throws IoError
// Throws IoError when the file cannot be read and ParseError naming the file and the problem: another format, a
// newer version, an unknown descriptor kind, a size that disagrees with the file's length (truncated), a checksum that
// does not match (corrupted), graph offsets or neighbours out of range.
Vocabulary loadVocabulary(const std::string& path);

// The checksum a file ends with, over its first n bytes: for tools that write the format (the fuzzer seals its
// inputs with it, so that it reaches what lies behind the check).
std::uint64_t vocabularyChecksum(const char* data, std::size_t n);

}  // namespace strata
