#pragma once
// Frame files and their assembly into an animation by ffmpeg (if installed).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vbi/render/image.h"

namespace vbi::render {

/// DIR/frames/CASE/frame_NNNNN.png (index >= 0, five digits, zero-padded).
std::filesystem::path frame_path(const std::filesystem::path& dir, const std::string& case_name,
                                 int index);

struct AnimationResult {
  bool made = false;   ///< true if the MP4 (and the preview, if asked) were written
  std::string notice;  ///< one line for the user when made == false, else empty
};

/// Assembles frames_dir/frame_NNNNN.png into an H.264 MP4 (libx264, yuv420p, even
/// dimensions) at `fps` and, unless `preview` is empty, a small looping animated
/// preview (.webp or .gif, chosen by extension, at most 480 px wide and 10 fps).
/// ffmpeg is spawned without a shell; outputs are written atomically. Without
/// ffmpeg on PATH, or if it fails, nothing is thrown: made = false with a notice,
/// and the frames stay. Throws vbi::InputError for a bad fps or preview extension.
AnimationResult assemble_animation(const std::filesystem::path& frames_dir, double fps,
                                   const std::filesystem::path& mp4,
                                   const std::filesystem::path& preview);

/// The same MP4 (and preview) as assemble_animation(), encoded while the frames are drawn:
/// ffmpeg reads raw RGBA frames from a pipe, so it needs no PNG decoding and its encoding
/// overlaps the drawing of later frames instead of waiting for the last one. Frames are
/// given in order (add() from one thread at a time). Without ffmpeg on PATH the encoder is
/// inactive and finish() returns the notice; an ffmpeg that fails is reported by finish()
/// and leaves no output. Outputs are written atomically. Throws vbi::InputError for a bad
/// fps, preview extension or size.
class AnimationEncoder {
 public:
  AnimationEncoder(double fps, int width, int height, const std::filesystem::path& mp4,
                   const std::filesystem::path& preview);
  ~AnimationEncoder();
  AnimationEncoder(const AnimationEncoder&) = delete;
  AnimationEncoder& operator=(const AnimationEncoder&) = delete;
  /// Whether ffmpeg was started (false: add() does nothing, finish() says why).
  bool active() const;
  /// The next frame, width x height as given to the constructor (else vbi::Error).
  void add(const Image& frame);
  /// Ends the input, waits for ffmpeg and commits the outputs. Once.
  AnimationResult finish();

 private:
  struct Output;
  std::vector<std::unique_ptr<Output>> outputs_;
  std::string ffmpeg_, notice_;
  int width_ = 0, height_ = 0;
  long frames_ = 0;
  bool finished_ = false;
};

/// Full path of an executable found in an absolute PATH entry, or empty. Empty and
/// relative entries (the current folder) are skipped.
std::filesystem::path find_on_path(const std::string& program);

/// How a path is handed to ffmpeg: absolute, with the "file:" protocol prefix; when
/// `pattern` (an image2 input ending in frame_%05d.png), every other '%' is doubled.
std::string ffmpeg_path_argument(const std::filesystem::path& path, bool pattern);

}  // namespace vbi::render
