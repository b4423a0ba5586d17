#include "vbi/render/animation.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <system_error>
#include <vector>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"

extern char** environ;

namespace vbi::render {
namespace fs = std::filesystem;

fs::path frame_path(const fs::path& dir, const std::string& case_name, int index) {
  return dir / "frames" / case_name / fmt::format("frame_{:05d}.png", index);
}

fs::path find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string_view rest(path);
  while (true) {
    const auto colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    // An empty entry (or ".", or any relative one) means the current folder, which may
    // be the user's download folder: never run a program found there.
    if (!dir.empty() && dir.front() == '/') {
      const fs::path candidate = fs::path(std::string(dir)) / program;
      if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate))
        return candidate;
    }
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return {};
}

std::string ffmpeg_path_argument(const fs::path& path, bool pattern) {
  // "file:" stops ffmpeg reading a name such as "pipe:1" or "http:x" as a protocol, and
  // a leading "-" as an option. In an image2 pattern every literal '%' is doubled so
  // only the frame number's %05d is a directive (ffmpeg image2 demuxer, "pattern" type).
  std::string text = fs::absolute(path).string();
  if (pattern) {
    std::string escaped;
    const std::string directive = "frame_%05d.png";
    const bool ends =
        text.size() >= directive.size() &&
        text.compare(text.size() - directive.size(), directive.size(), directive) == 0;
    const std::size_t keep = ends ? text.size() - directive.size() : text.size();
    for (std::size_t i = 0; i < keep; ++i) {
      escaped += text[i];
      if (text[i] == '%') escaped += '%';
    }
    text = escaped + text.substr(keep);
  }
  return "file:" + text;
}

namespace {

struct RunResult {
  bool ok = false;
  std::string last_error_line;
};

/// Starts argv[0] (an absolute path, never searched for) without a shell; stdin from
/// /dev/null, stdout and stderr to `log`. pid = 0 and the reason in `error` if it cannot.
struct Started {
  pid_t pid = 0;
  std::string error;
};
/// With `input` >= 0 the child's stdin is that descriptor (the read end of a pipe).
Started start(const std::vector<std::string>& args, const fs::path& log, int input = -1) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (input >= 0)
    posix_spawn_file_actions_adddup2(&actions, input, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  Started s;
  const int rc = posix_spawn(&s.pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    s.pid = 0;
    s.error = fmt::format("cannot start {}: {}", args[0], std::generic_category().message(rc));
  }
  return s;
}

/// Waits for a started process; its last log line when it failed.
RunResult finish(const Started& s, const std::string& program, const fs::path& log) {
  RunResult result;
  if (s.pid == 0) {
    result.last_error_line = s.error;
    return result;
  }
  int status = 0;
  while (::waitpid(s.pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  result.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!result.ok) {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) result.last_error_line = line;
    if (result.last_error_line.empty())
      result.last_error_line = fmt::format("{} exited with status {}", program, status);
  }
  return result;
}

std::string fps_text(double fps) { return fmt::format("{:.6g}", fps); }

constexpr double kPreviewFps = 10.0;

/// Every how many frames the streamed preview takes one: fps / 10 when that is a whole
/// number above 1, else 1 (then ffmpeg's fps filter picks the frames). Why: at 30 fps the
/// preview's ffmpeg was sent every 2 MB raw frame (960x540) through its pipe and kept one
/// in three; now it is sent frames 0, 3, 6, ... at 10 fps (the filter had kept another
/// phase of the same one in three, by its rounding: the same 89 frames of 0.1 s each for
/// the arch animation).
int preview_stride(double fps) {
  const double ratio = fps / kPreviewFps;
  const double whole = std::round(ratio);
  return whole > 1 && std::abs(ratio - whole) < 1e-9 * ratio ? static_cast<int>(whole) : 1;
}

void check_arguments(double fps, const fs::path& preview) {
  if (!std::isfinite(fps) || fps <= 0 || fps > 240)
    throw InputError(fmt::format("animation frame rate must be in (0, 240] fps, found {}", fps));
  const std::string ext = preview.extension().string();
  if (!preview.empty() && ext != ".webp" && ext != ".gif")
    throw InputError(
        fmt::format("animation preview {} must end in .webp or .gif", preview.string()));
}

/// ffmpeg's arguments after the input for one output: the MP4 or the preview (by `mp4`).
/// `fps` is the rate of the frames this output is given (for the preview: after the stride).
void add_output_arguments(std::vector<std::string>& args, bool mp4, const std::string& ext,
                          double fps) {
  if (mp4) {
    // H.264 in yuv420p needs even dimensions; faststart lets browsers play it at once.
    // One x264 thread: the frames arrive at the renderer's pace (tens per second), far
    // below what one thread encodes at this size, and x264's own threads only add
    // synchronisation (3.7 CPU-s instead of 4.9 on the arch study's 266 frames). Preset
    // "veryfast" at crf 18: on those frames (960x540) x264 itself takes 1.4 CPU-s against
    // 2.3 for "faster" at crf 20 (measured side by side, PNG decoding subtracted), for an
    // SSIM against the frames of 0.9841 against 0.9839 (ffmpeg's ssim filter, RGB) and
    // 1.13 MB against 0.95 MB; the side-by-side's 266 frames 1.4 against 2.2 CPU-s, 0.96 MB
    // against 0.80 MB. The encoder runs beside the frames' rendering on the same two
    // cores, so its CPU is the job's time.
    for (const char* a :
         {"-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-c:v", "libx264", "-threads", "1", "-preset",
          "veryfast", "-crf", "18", "-pix_fmt", "yuv420p", "-movflags", "+faststart"})
      args.emplace_back(a);
  } else if (ext == ".webp") {
    const std::string vf = fmt::format("fps={},scale='min(480,iw)':-2:flags=lanczos",
                                       fps_text(std::min(fps, kPreviewFps)));
    for (const char* a : {"-c:v", "libwebp_anim", "-lossless", "0", "-q:v", "55", "-loop", "0"})
      args.emplace_back(a);
    args.insert(args.end(), {"-vf", vf});
  } else {
    // A palette made from the frames keeps the GIF's colours faithful.
    const std::string vf = fmt::format(
        "fps={},scale='min(480,iw)':-2:flags=lanczos,split[a][b];[a]palettegen=max_colors=128[p];"
        "[b][p]paletteuse=dither=bayer",
        fps_text(std::min(fps, kPreviewFps)));
    args.insert(args.end(), {"-vf", vf, "-loop", "0"});
  }
}

}  // namespace

AnimationResult assemble_animation(const fs::path& frames_dir, double fps, const fs::path& mp4,
                                   const fs::path& preview) {
  check_arguments(fps, preview);
  const std::string ext = preview.extension().string();

  // The first frame's number: ffmpeg's image2 reader needs it when it is not 0.
  static const std::regex pattern(R"(frame_(\d{5})\.png)");
  int first = -1, count = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(frames_dir, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, pattern)) {
      const int index = std::stoi(m[1]);
      first = first < 0 ? index : std::min(first, index);
      ++count;
    }
  }
  if (count == 0)
    return {false, fmt::format("no frames (frame_NNNNN.png) in {}: animation not assembled",
                               frames_dir.string())};
  const fs::path ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty())
    return {
        false,
        fmt::format("ffmpeg not found on PATH: animation not assembled; the {} frames stay in {}",
                    count, frames_dir.string())};

  const std::string input = ffmpeg_path_argument(frames_dir / "frame_%05d.png", true);
  std::vector<std::string> common{
      ffmpeg.string(), "-nostdin",    "-hide_banner",  "-loglevel",           "error", "-y",
      "-framerate",    fps_text(fps), "-start_number", std::to_string(first), "-i",    input};
  // The MP4 and the preview are encoded at the same time: libwebp's animation encoder
  // works on one core, x264 on the other (about 2.6 s of the 960x540 arch animation's
  // 270 frames that would otherwise leave a core idle).
  struct Job {
    fs::path out, temp, log;
    Started process;
  };
  std::vector<Job> jobs;
  for (const auto& out : {mp4, preview}) {
    if (out.empty()) continue;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    Job job{out,
            temp_name_for(out),
            temp_name_for(out.parent_path() / (out.filename().string() + ".log")),
            {}};
    std::vector<std::string> args = common;
    add_output_arguments(args, out == mp4, ext, fps);
    args.push_back(ffmpeg_path_argument(job.temp, false));
    job.process = start(args, job.log);
    jobs.push_back(std::move(job));
  }
  // Every started process is waited for before anything is reported.
  std::vector<RunResult> results;
  for (const auto& job : jobs) {
    results.push_back(finish(job.process, ffmpeg.string(), job.log));
    fs::remove(job.log, ec);
  }
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (!results[k].ok) {
      for (const auto& job : jobs) fs::remove(job.temp, ec);
      return {false,
              fmt::format("ffmpeg could not make {}: {}; the frames stay in {}",
                          jobs[k].out.string(), results[k].last_error_line, frames_dir.string())};
    }
  for (const auto& job : jobs) commit_temp_file(job.temp, job.out);
  return {true, ""};
}

// ---------------------------------------------------------------- streaming encoder

struct AnimationEncoder::Output {
  fs::path out, temp, log;
  int pipe = -1;  // write end, -1 once closed
  Started process;
  bool broken = false;  // ffmpeg stopped reading
  int stride = 1;       // every stride-th frame is given to this output
};

AnimationEncoder::AnimationEncoder(double fps, int width, int height, const fs::path& mp4,
                                   const fs::path& preview)
    : width_(width), height_(height) {
  check_arguments(fps, preview);
  if (width <= 0 || height <= 0)
    throw InputError(
        fmt::format("animation frames must be at least 1x1, found {}x{}", width, height));
  const fs::path ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    notice_ = fmt::format("ffmpeg not found on PATH: animation {} not made; the frames stay",
                          mp4.string());
    return;
  }
  ffmpeg_ = ffmpeg.string();
  // Raw RGBA frames on stdin, in order: nothing to decode, and the encoders work while
  // the next frames are drawn instead of after the last one.
  auto common = [&](double rate) {
    return std::vector<std::string>{
        ffmpeg_,      "-nostdin",     "-hide_banner", "-loglevel",
        "error",      "-y",           "-f",           "rawvideo",
        "-pix_fmt",   "rgba",         "-s",           fmt::format("{}x{}", width, height),
        "-framerate", fps_text(rate), "-i",           "pipe:0"};
  };
  const std::string ext = preview.extension().string();
  std::error_code ec;
  for (const auto& out : {mp4, preview}) {
    if (out.empty()) continue;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    auto o = std::make_unique<Output>();
    o->out = out;
    o->temp = temp_name_for(out);
    o->log = temp_name_for(out.parent_path() / (out.filename().string() + ".log"));
    int fds[2];
    // Close-on-exec, so that the second ffmpeg does not hold the first one's pipe open.
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      o->broken = true;
      o->process.error =
          fmt::format("cannot make a pipe for ffmpeg: {}", std::generic_category().message(errno));
      outputs_.push_back(std::move(o));
      continue;
    }
    o->stride = out == mp4 ? 1 : preview_stride(fps);
    const double rate = fps / o->stride;
    std::vector<std::string> args = common(rate);
    add_output_arguments(args, out == mp4, ext, rate);
    args.push_back(ffmpeg_path_argument(o->temp, false));
    o->process = start(args, o->log, fds[0]);
    ::close(fds[0]);
    o->pipe = fds[1];
    if (o->process.pid == 0) o->broken = true;
    outputs_.push_back(std::move(o));
  }
}

AnimationEncoder::~AnimationEncoder() {
  if (finished_) return;
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; the temporaries are removed by finish() where it can.
  }
}

bool AnimationEncoder::active() const { return !outputs_.empty(); }

void AnimationEncoder::add(const Image& frame) {
  if (frame.width != width_ || frame.height != height_)
    throw Error(fmt::format("animation frame is {}x{}, the encoder takes {}x{}", frame.width,
                            frame.height, width_, height_));
  // A write to a pipe whose reader has gone raises SIGPIPE, which would end vbi: it is held
  // back in this thread for the write (the write then fails with EPIPE), and taken off again.
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  bool lost = false;
  for (auto& o : outputs_) {
    if (o->broken || o->pipe < 0 || frames_ % o->stride != 0) continue;
    const auto* p = frame.rgba.data();
    std::size_t left = frame.rgba.size();
    while (left > 0) {
      const ssize_t n = ::write(o->pipe, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        o->broken = lost = true;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  if (lost) {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_signal, nullptr, &zero) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  ++frames_;
}

AnimationResult AnimationEncoder::finish() {
  if (finished_) return {false, "the animation encoder was already finished"};
  finished_ = true;
  if (outputs_.empty()) return {false, notice_};
  std::vector<RunResult> results;
  std::error_code ec;
  for (auto& o : outputs_) {
    if (o->pipe >= 0) ::close(o->pipe);  // end of input: ffmpeg writes the file and exits
    o->pipe = -1;
    results.push_back(::vbi::render::finish(o->process, ffmpeg_, o->log));
    fs::remove(o->log, ec);
  }
  std::string failure;
  for (std::size_t k = 0; k < outputs_.size() && failure.empty(); ++k)
    if (!results[k].ok)
      failure = fmt::format("ffmpeg could not make {}: {}; the frames stay",
                            outputs_[k]->out.string(), results[k].last_error_line);
  if (failure.empty() && frames_ == 0) failure = "no frames given: animation not made";
  if (!failure.empty()) {
    for (auto& o : outputs_) fs::remove(o->temp, ec);
    return {false, failure};
  }
  for (auto& o : outputs_) commit_temp_file(o->temp, o->out);
  return {true, ""};
}

}  // namespace vbi::render
