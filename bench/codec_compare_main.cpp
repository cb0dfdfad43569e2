// Serial codec cost per frame: encodeFrame and FrameDecoder::feed of a SensorFrame of 4 and
// 16 channels, median of 9 x 200 000 calls. Built twice by bench/codec_compare.sh, against
// the C++ codec of an older revision and against this tree's wrapper of the C codec.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>
#include "softgrip/io/frame_codec.hpp"
using namespace softgrip::io;
template <class F> double perCall(F f) {
  std::vector<double> r;
  for (int k = 0; k < 9; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 200000; ++i) f();
    r.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / 200000);
  }
  std::sort(r.begin(), r.end());
  return r[4];
}
volatile std::size_t sink;
int main() {
  for (int ch : {4, 16}) {
    SensorFrame f; f.channels = ch; f.board_time_us = 123456;
    for (int i = 0; i < ch; ++i) f.flex[i] = 1000 + i, f.pressure[i] = 400 + i;
    Message m{7, f}; std::uint8_t buf[kMaxFrame];
    double e = perCall([&] { ++m.seq; sink = encodeFrame(m, buf); });
    std::size_t n = encodeFrame(m, buf); FrameDecoder d; Message out;
    double dd = perCall([&] { for (std::size_t i = 0; i < n; ++i) d.feed(buf[i], out); sink = out.seq; });
    std::printf("channels=%d encode_ns=%.1f decode_ns=%.1f\n", ch, e, dd);
  }
}
