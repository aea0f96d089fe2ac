#include "rl/render/video_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace rl {
namespace fs = std::filesystem;

namespace {

std::string av_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

/// A frame's colours at 5 bits a channel: a popularity palette of at most 256
/// of them (the mean colour of each of the most used bins), every pixel then
/// mapped to the nearest entry.
class GifPalette {
 public:
  void quantise(const RgbFrame& frame, std::uint8_t* indices, int line_size,
                std::uint32_t* palette) {
    counts_.assign(kBins, 0);
    sums_.assign(kBins * 3, 0);
    for (std::size_t p = 0; p < frame.pixels.size(); p += 3) {
      const std::size_t bin = bin_of(&frame.pixels[p]);
      ++counts_[bin];
      for (int c = 0; c < 3; ++c) sums_[bin * 3 + c] += frame.pixels[p + c];
    }
    std::vector<std::uint32_t> used;
    for (std::uint32_t bin = 0; bin < kBins; ++bin) {
      if (counts_[bin] > 0) used.push_back(bin);
    }
    std::sort(used.begin(), used.end(), [&](std::uint32_t a, std::uint32_t b) {
      return counts_[a] != counts_[b] ? counts_[a] > counts_[b] : a < b;
    });
    const std::size_t entries = std::min<std::size_t>(256, used.size());
    std::vector<std::array<int, 3>> colours(entries);
    for (std::size_t k = 0; k < entries; ++k) {
      for (int c = 0; c < 3; ++c) {
        colours[k][static_cast<std::size_t>(c)] =
            static_cast<int>(sums_[used[k] * 3 + static_cast<std::size_t>(c)] / counts_[used[k]]);
      }
      palette[k] = 0xFF000000u | static_cast<std::uint32_t>(colours[k][0]) << 16 |
                   static_cast<std::uint32_t>(colours[k][1]) << 8 |
                   static_cast<std::uint32_t>(colours[k][2]);
    }
    for (std::size_t k = entries; k < 256; ++k) palette[k] = 0xFF000000u;
    index_of_.assign(kBins, 0);
    for (const std::uint32_t bin : used) {
      const int r = static_cast<int>(sums_[bin * 3] / counts_[bin]);
      const int g = static_cast<int>(sums_[bin * 3 + 1] / counts_[bin]);
      const int b = static_cast<int>(sums_[bin * 3 + 2] / counts_[bin]);
      std::size_t best = 0;
      int best_distance = INT32_MAX;
      for (std::size_t k = 0; k < entries; ++k) {
        const int dr = r - colours[k][0], dg = g - colours[k][1], db = b - colours[k][2];
        const int distance = dr * dr + dg * dg + db * db;
        if (distance < best_distance) best_distance = distance, best = k;
      }
      index_of_[bin] = static_cast<std::uint8_t>(best);
    }
    for (int y = 0; y < frame.height; ++y) {
      for (int x = 0; x < frame.width; ++x) {
        indices[y * line_size + x] = index_of_[bin_of(frame.at(x, y))];
      }
    }
  }

 private:
  static constexpr std::uint32_t kBins = 1u << 15;
  static std::size_t bin_of(const std::uint8_t* p) {
    return static_cast<std::size_t>((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
  }
  std::vector<std::uint64_t> counts_, sums_;
  std::vector<std::uint8_t> index_of_;
};

}  // namespace

struct VideoWriter::Encoder {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* picture = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* to_yuv = nullptr;
  bool gif = false;
  int width = 0, height = 0;         ///< the frames'
  std::vector<std::uint8_t> padded;  ///< MP4: a frame padded to even sides, RGB
  GifPalette palette;
  std::int64_t next_pts = 0;
  bool header_written = false, trailer_written = false;

  ~Encoder() {
    sws_freeContext(to_yuv);
    av_packet_free(&packet);
    av_frame_free(&picture);
    avcodec_free_context(&codec);
    if (format) {
      // An abandoned video still gets its trailer (into the partial file, which
      // is removed): FFmpeg's GIF muxer frees the packet it holds back only there.
      if (header_written && !trailer_written) av_write_trailer(format);
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  void check(int code, const fs::path& path, const char* what) const {
    if (code < 0) {
      throw std::runtime_error("cannot write the video " + path.string() + ": " + what + ": " +
                               av_message(code));
    }
  }

  void open(const fs::path& partial, const fs::path& path, int fps, int stride) {
    check(avformat_alloc_output_context2(&format, nullptr, gif ? "gif" : "mp4", partial.c_str()),
          path, "the container");
    const AVCodec* encoder = avcodec_find_encoder_by_name(gif ? "gif" : "libx264");
    if (!encoder) {
      throw std::runtime_error("cannot write the video " + path.string() + ": FFmpeg has no " +
                               (gif ? "gif" : "libx264") + " encoder");
    }
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(encoder);
    packet = av_packet_alloc();
    picture = av_frame_alloc();
    if (!stream || !codec || !packet || !picture) check(AVERROR(ENOMEM), path, "memory");
    const int coded_width = gif ? width : width + width % 2;
    const int coded_height = gif ? height : height + height % 2;
    codec->width = coded_width;
    codec->height = coded_height;
    codec->time_base = AVRational{stride, fps};
    codec->framerate = AVRational{fps, stride};
    codec->pix_fmt = gif ? AV_PIX_FMT_PAL8 : AV_PIX_FMT_YUV420P;
    codec->thread_count = 1;  // the same bytes on every run
    if (!gif) {
      av_opt_set(codec->priv_data, "preset", "medium", 0);
      av_opt_set(codec->priv_data, "crf", "23", 0);
    }
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(codec, encoder, nullptr), path, "the encoder");
    check(avcodec_parameters_from_context(stream->codecpar, codec), path, "the stream");
    stream->time_base = codec->time_base;
    check(avio_open(&format->pb, partial.c_str(), AVIO_FLAG_WRITE), path, "the file");
    AVDictionary* options = nullptr;
    if (!gif) av_dict_set(&options, "movflags", "+faststart", 0);
    const int written = avformat_write_header(format, &options);
    av_dict_free(&options);
    check(written, path, "the header");
    header_written = true;
    picture->format = codec->pix_fmt;
    picture->width = coded_width;
    picture->height = coded_height;
    check(av_frame_get_buffer(picture, 0), path, "a frame");
    if (!gif) {
      padded.assign(static_cast<std::size_t>(coded_width) * coded_height * 3, 255);
      to_yuv =
          sws_getContext(coded_width, coded_height, AV_PIX_FMT_RGB24, coded_width, coded_height,
                         AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
      if (!to_yuv) check(AVERROR(EINVAL), path, "the colour conversion");
    }
  }

  void encode(const RgbFrame& frame, const fs::path& path) {
    check(av_frame_make_writable(picture), path, "a frame");
    if (gif) {
      palette.quantise(frame, picture->data[0], picture->linesize[0],
                       reinterpret_cast<std::uint32_t*>(picture->data[1]));
    } else {
      const int coded_width = codec->width;
      for (int y = 0; y < frame.height; ++y) {
        std::memcpy(&padded[static_cast<std::size_t>(y) * coded_width * 3], frame.at(0, y),
                    static_cast<std::size_t>(frame.width) * 3);
      }
      const std::uint8_t* source[] = {padded.data()};
      const int source_stride[] = {coded_width * 3};
      sws_scale(to_yuv, source, source_stride, 0, codec->height, picture->data, picture->linesize);
    }
    picture->pts = next_pts++;
    check(avcodec_send_frame(codec, picture), path, "encoding");
    drain(path);
  }

  void drain(const fs::path& path) {
    for (;;) {
      const int received = avcodec_receive_packet(codec, packet);
      if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
      check(received, path, "encoding");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), path, "writing");
    }
  }

  void close(const fs::path& path) {
    check(avcodec_send_frame(codec, nullptr), path, "encoding");
    drain(path);
    trailer_written = true;  // tried once, whatever it says
    check(av_write_trailer(format), path, "the trailer");
    check(avio_closep(&format->pb), path, "closing the file");
  }
};

bool VideoWriter::writes(const fs::path& path) {
  return path.extension() == ".mp4" || path.extension() == ".gif";
}

VideoWriter::VideoWriter(fs::path path, int fps, int stride)
    : path_(std::move(path)), fps_(fps), stride_(stride) {
  if (!writes(path_)) {
    throw std::invalid_argument("a video is written as .mp4 or .gif, not '" + path_.string() + "'");
  }
  if (fps < 1 || fps > 240) {
    throw std::invalid_argument("a video's frames per second must be 1-240, got " +
                                std::to_string(fps));
  }
  if (stride < 1) {
    throw std::invalid_argument("a video keeps every k-th frame for k of 1 or more, got " +
                                std::to_string(stride));
  }
  partial_ = path_;
  partial_ += ".partial";
  // FFmpeg's notes (libx264's statistics) would fill the console; its errors
  // come back as exceptions here.
  av_log_set_level(AV_LOG_ERROR);
}

VideoWriter::~VideoWriter() {
  if (!encoder_) return;
  encoder_.reset();
  std::error_code ignored;
  fs::remove(partial_, ignored);
}

void VideoWriter::add(const RgbFrame& frame) {
  if (frame.width <= 0 || frame.height <= 0 ||
      frame.pixels.size() != static_cast<std::size_t>(frame.width) * frame.height * 3) {
    throw std::invalid_argument("a video frame of " + std::to_string(frame.width) + " x " +
                                std::to_string(frame.height) +
                                " pixels needs width * height * 3 "
                                "bytes");
  }
  if (!encoder_) {
    if (!path_.parent_path().empty()) fs::create_directories(path_.parent_path());
    encoder_ = std::make_unique<Encoder>();
    encoder_->gif = path_.extension() == ".gif";
    encoder_->width = frame.width;
    encoder_->height = frame.height;
    encoder_->open(partial_, path_, fps_, stride_);
  } else if (frame.width != encoder_->width || frame.height != encoder_->height) {
    throw std::invalid_argument("the frames of " + path_.string() + " changed size from " +
                                std::to_string(encoder_->width) + " x " +
                                std::to_string(encoder_->height) + " to " +
                                std::to_string(frame.width) + " x " + std::to_string(frame.height));
  }
  encoder_->encode(frame, path_);
  ++frames_;
}

void VideoWriter::finish() {
  if (!encoder_) throw std::runtime_error("no frames to write to " + path_.string());
  encoder_->close(path_);
  encoder_.reset();
  std::error_code error;
  fs::rename(partial_, path_, error);
  if (error) {
    fs::remove(partial_, error);
    throw std::runtime_error("cannot move the video into place at " + path_.string());
  }
}

}  // namespace rl
