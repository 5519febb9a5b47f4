#pragma once
// A small PNG reader for the browser test (screenshots of headless Chromium): zlib inflate
// (RFC 1950/1951: stored, fixed and dynamic Huffman blocks, after Mark Adler's puff) and PNG
// scanline unfiltering, for 8-bit RGB and RGBA non-interlaced images. Throws
// std::runtime_error on anything else or on corrupt data.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep::test {

struct PngImage {
  std::uint32_t width = 0, height = 0;
  std::vector<std::array<std::uint8_t, 3>> rgb;  ///< row-major; alpha dropped
  std::array<std::uint8_t, 3> at(std::uint32_t x, std::uint32_t y) const {
    return rgb.at(static_cast<std::size_t>(y) * width + x);
  }
};

namespace png_detail {

class Bits {
 public:
  explicit Bits(const std::vector<std::uint8_t>& d, std::size_t start) : d_(d), pos_(start) {}
  int bit() {
    if (count_ == 0) {
      if (pos_ >= d_.size()) throw std::runtime_error("inflate: out of input");
      buf_ = d_[pos_++];
      count_ = 8;
    }
    const int b = static_cast<int>(buf_ & 1u);
    buf_ >>= 1;
    --count_;
    return b;
  }
  int bits(int n) {
    int v = 0;
    for (int i = 0; i < n; ++i) v |= bit() << i;
    return v;
  }
  void align() { count_ = 0; }
  std::uint8_t byte() {
    if (pos_ >= d_.size()) throw std::runtime_error("inflate: out of input");
    return d_[pos_++];
  }

 private:
  const std::vector<std::uint8_t>& d_;
  std::size_t pos_;
  unsigned buf_ = 0;
  int count_ = 0;
};

struct Huffman {
  std::array<int, 16> count{};
  std::vector<int> symbol;
  explicit Huffman(const std::vector<int>& lengths) {
    for (int l : lengths) ++count[static_cast<std::size_t>(l)];
    count[0] = 0;
    std::array<int, 16> offs{};
    for (std::size_t l = 1; l < 16; ++l) offs[l] = offs[l - 1] + count[l - 1];
    symbol.assign(lengths.size(), 0);
    for (std::size_t s = 0; s < lengths.size(); ++s)
      if (lengths[s] != 0)
        symbol[static_cast<std::size_t>(offs[static_cast<std::size_t>(lengths[s])]++)] =
            static_cast<int>(s);
  }
  int decode(Bits& in) const {
    int code = 0, first = 0, index = 0;
    for (std::size_t len = 1; len < 16; ++len) {
      code |= in.bit();
      const int n = count[len];
      if (code - n < first) return symbol[static_cast<std::size_t>(index + (code - first))];
      index += n;
      first += n;
      first <<= 1;
      code <<= 1;
    }
    throw std::runtime_error("inflate: bad Huffman code");
  }
};

inline void codes(Bits& in, std::vector<std::uint8_t>& out, const Huffman& lit,
                  const Huffman& dist) {
  static const int kLenBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                   31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const int kLenExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const int kDistBase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                    33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                    1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const int kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  for (;;) {
    int s = lit.decode(in);
    if (s < 256) {
      out.push_back(static_cast<std::uint8_t>(s));
    } else if (s == 256) {
      return;
    } else {
      s -= 257;
      if (s >= 29) throw std::runtime_error("inflate: bad length symbol");
      const int len = kLenBase[s] + in.bits(kLenExtra[s]);
      const int ds = dist.decode(in);
      if (ds >= 30) throw std::runtime_error("inflate: bad distance symbol");
      const std::size_t d = static_cast<std::size_t>(kDistBase[ds] + in.bits(kDistExtra[ds]));
      if (d > out.size()) throw std::runtime_error("inflate: distance too far back");
      for (int k = 0; k < len; ++k) out.push_back(out[out.size() - d]);
    }
  }
}

/** Inflates a zlib stream (2-byte header, deflate data; the Adler-32 trailer is not checked). */
inline std::vector<std::uint8_t> inflateZlib(const std::vector<std::uint8_t>& z) {
  if (z.size() < 2 || (z[0] & 0x0F) != 8 || ((z[0] << 8) | z[1]) % 31 != 0)
    throw std::runtime_error("inflate: not a zlib stream");
  Bits in(z, 2);
  std::vector<std::uint8_t> out;
  int last = 0;
  do {
    last = in.bit();
    const int type = in.bits(2);
    if (type == 0) {
      in.align();
      const int len = in.byte() | (in.byte() << 8);
      const int nlen = in.byte() | (in.byte() << 8);
      if (len != (~nlen & 0xFFFF)) throw std::runtime_error("inflate: bad stored block");
      for (int k = 0; k < len; ++k) out.push_back(in.byte());
    } else if (type == 1) {
      std::vector<int> l(288), d(30, 5);
      for (int s = 0; s < 288; ++s)
        l[static_cast<std::size_t>(s)] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
      codes(in, out, Huffman(l), Huffman(d));
    } else if (type == 2) {
      const int nlen = in.bits(5) + 257, ndist = in.bits(5) + 1, ncode = in.bits(4) + 4;
      static const int kOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                     11, 4,  12, 3, 13, 2, 14, 1, 15};
      std::vector<int> cl(19, 0);
      for (int k = 0; k < ncode; ++k) cl[static_cast<std::size_t>(kOrder[k])] = in.bits(3);
      const Huffman lencode(cl);
      std::vector<int> lengths;
      while (static_cast<int>(lengths.size()) < nlen + ndist) {
        const int sym = lencode.decode(in);
        if (sym < 16) {
          lengths.push_back(sym);
        } else {
          int rep = 0, val = 0;
          if (sym == 16) {
            if (lengths.empty()) throw std::runtime_error("inflate: repeat with no length");
            val = lengths.back();
            rep = 3 + in.bits(2);
          } else if (sym == 17) {
            rep = 3 + in.bits(3);
          } else {
            rep = 11 + in.bits(7);
          }
          for (int k = 0; k < rep; ++k) lengths.push_back(val);
        }
      }
      if (static_cast<int>(lengths.size()) != nlen + ndist)
        throw std::runtime_error("inflate: too many lengths");
      codes(in, out, Huffman(std::vector<int>(lengths.begin(), lengths.begin() + nlen)),
            Huffman(std::vector<int>(lengths.begin() + nlen, lengths.end())));
    } else {
      throw std::runtime_error("inflate: bad block type");
    }
  } while (!last);
  return out;
}

inline std::uint32_t be32(const std::vector<std::uint8_t>& d, std::size_t at) {
  return (std::uint32_t{d.at(at)} << 24) | (std::uint32_t{d.at(at + 1)} << 16) |
         (std::uint32_t{d.at(at + 2)} << 8) | std::uint32_t{d.at(at + 3)};
}

}  // namespace png_detail

inline PngImage readPng(const std::string& path) {
  using namespace png_detail;
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> d((std::istreambuf_iterator<char>(f)),
                                    std::istreambuf_iterator<char>());
  static const std::uint8_t kSig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (d.size() < 8 || !std::equal(kSig, kSig + 8, d.begin()))
    throw std::runtime_error("readPng(): " + path + " is not a PNG file");
  PngImage img;
  int colour = -1;
  std::vector<std::uint8_t> z;
  for (std::size_t at = 8; at + 8 <= d.size();) {
    const std::uint32_t len = be32(d, at);
    const std::string type(d.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           d.begin() + static_cast<std::ptrdiff_t>(at + 8));
    const std::size_t data = at + 8;
    if (data + len > d.size()) throw std::runtime_error("readPng(): truncated chunk " + type);
    if (type == "IHDR") {
      img.width = be32(d, data);
      img.height = be32(d, data + 4);
      colour = d[data + 9];
      if (d[data + 8] != 8 || (colour != 2 && colour != 6) || d[data + 12] != 0)
        throw std::runtime_error("readPng(): only 8-bit RGB/RGBA non-interlaced images");
    } else if (type == "IDAT") {
      z.insert(z.end(), d.begin() + static_cast<std::ptrdiff_t>(data),
               d.begin() + static_cast<std::ptrdiff_t>(data + len));
    } else if (type == "IEND") {
      break;
    }
    at = data + len + 4;
  }
  if (colour < 0) throw std::runtime_error("readPng(): no IHDR");
  const std::vector<std::uint8_t> raw = inflateZlib(z);
  const std::size_t bpp = colour == 6 ? 4 : 3, stride = img.width * bpp;
  if (raw.size() < img.height * (stride + 1))
    throw std::runtime_error("readPng(): short image data");
  std::vector<std::uint8_t> pix(img.height * stride);
  for (std::size_t y = 0; y < img.height; ++y) {
    const std::uint8_t filter = raw[y * (stride + 1)];
    const std::uint8_t* line = &raw[y * (stride + 1) + 1];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= bpp ? pix[y * stride + x - bpp] : 0;
      const int b = y > 0 ? pix[(y - 1) * stride + x] : 0;
      const int c = (x >= bpp && y > 0) ? pix[(y - 1) * stride + x - bpp] : 0;
      int v = line[x];
      switch (filter) {
        case 0:
          break;
        case 1:
          v += a;
          break;
        case 2:
          v += b;
          break;
        case 3:
          v += (a + b) / 2;
          break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          v += (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default:
          throw std::runtime_error("readPng(): bad filter type");
      }
      pix[y * stride + x] = static_cast<std::uint8_t>(v & 0xFF);
    }
  }
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height);
  for (std::size_t i = 0; i < img.rgb.size(); ++i)
    img.rgb[i] = {pix[i * bpp], pix[i * bpp + 1], pix[i * bpp + 2]};
  return img;
}

}  // namespace clearstep::test
