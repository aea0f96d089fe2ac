#pragma once
// What a video file holds, read back with FFmpeg's demuxer: its frame size,
// its number of frames and its frame rate. Tests check written videos with
// it.

extern "C" {
#include <libavformat/avformat.h>
}

#include <filesystem>
#include <stdexcept>
#include <string>

namespace rl::testing {

struct VideoProbe {
  int width = 0;
  int height = 0;
  int frames = 0;
  double fps = 0;
};

/// Opens `path` and counts the packets of its video stream (one per frame for
/// the H.264 and GIF files the project writes); throws if it is not a video.
inline VideoProbe probe_video(const std::filesystem::path& path) {
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    throw std::runtime_error("cannot open the video " + path.string());
  }
  VideoProbe probe;
  const int stream = avformat_find_stream_info(format, nullptr) < 0
                         ? -1
                         : av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) {
    avformat_close_input(&format);
    throw std::runtime_error("no video stream in " + path.string());
  }
  const AVStream* video = format->streams[stream];
  probe.width = video->codecpar->width;
  probe.height = video->codecpar->height;
  AVPacket* packet = av_packet_alloc();
  while (av_read_frame(format, packet) >= 0) {
    probe.frames += packet->stream_index == stream;
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  // The stream's own rate: its average counts the span from the first frame
  // to the start of the last, one frame short.
  probe.fps = av_q2d(video->r_frame_rate);
  avformat_close_input(&format);
  return probe;
}

}  // namespace rl::testing
