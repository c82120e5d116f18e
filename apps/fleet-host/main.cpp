// fleet-host: a VR-style host application. It owns a GLFW window with an OpenGL core-profile
// context and the frame loop, draws its own scene (a floor grid, a box standing in for a
// controller), and has Fleet's isosurface drawn into its framebuffer by VTK through
// fleet::render::external_renderer, for two eyes side by side every frame.
//
// Keys: Up/Down (or the mouse wheel) move the iso value, Page Up/Down in bigger steps. Each new
// value is asked of a fleet::progressive_contour session: its low-resolution surface (a strided
// view of the volume, or the factor the frame budget picks) is on screen in the same frame, and
// the full-resolution surface, computed on the session's background thread, replaces it as soon
// as it is ready; a newer value cancels the older one's background work. Left/Right turn the
// head; O toggles opacity 0.5; Esc quits. Prints frame times.
//
// Slice mode (S, or --slice): a plane through the volume, cut by a fleet::slice_session (a
// coarse cut the frame budget or --stride picks, on the session's thread, then the full one) and
// coloured by a lookup table of the data; Up/Down (the wheel), Page Up/Down move it along its
// normal, T/G tilt it about the world x axis, F/H about the world y axis, I shows or hides the
// isosurface with it. The mouse stands in for a VR controller: a ray from the eye through the
// cursor, handed to the renderer as a controller pose, drawn with a marker at its hit on the
// surface or the slice; the value there is printed as it changes (--pointer X,Y: a fixed
// pointer, for scripted runs).
//
// Exit status: 0 done; 1 a runtime error (unreadable volume, failed screenshot); 2 a usage error;
// 77 no display or no OpenGL 3.2 core context could be had.
#include <GL/glew.h>
// GLEW before GLFW, so that GLFW does not include the system's gl.h first.
#include <GLFW/glfw3.h>

#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fleet/interactive.h"
#include "fleet/render/external_renderer.h"
#include "fleet/smp.h"
#include "host_scene.h"
#include "host_surface.h"
#if FLEET_HOST_SERIES
#include "host_series.h"
#endif
#include "options.h"

namespace {

using clock_type = std::chrono::steady_clock;
using fleet::render::mat4;

constexpr int kExitError = fleet::cli::exit_failure, kExitNoDisplay = 77;

struct options {
  std::string field = "tangle";
  int size = 128;
  std::string volume_path;
  std::string series_path;
  double fps = 10;
  std::optional<double> iso;
  double opacity = 1.0;
  int stride = 4;
  double budget_ms = 0;  // 0: the fixed stride
  int width = 1280, height = 640;
  long frames = 0;
  bool sweep = false;
  std::string screenshot;
  int threads = 0;
  bool quiet = false;
  bool slice = false;
  bool slice_with_surface = false;
  std::optional<std::array<double, 2>> pointer;  // window pixels, from the top left
};

using fleet::cli::finite_number;
using fleet::cli::integer_in;
using fleet::cli::number_above;
using fleet::cli::usage_error;

void add_options(CLI::App& app, options& o) {
  app.description(
      "A VR-style host: its own OpenGL scene and frame loop, Fleet's isosurface drawn into it\n"
      "for two eyes. Keys: Up/Down (or the mouse wheel) move the iso value, Page Up/Down in\n"
      "bigger steps; Left/Right turn the head; O toggles opacity 0.5; Esc quits.\n"
      "Slice mode: S toggles it; Up/Down (the wheel), Page Up/Down move the plane along its\n"
      "normal; T/G tilt it about the x axis, F/H about the y axis; I shows or hides the\n"
      "isosurface with the slice. The mouse is the controller: a ray from the eye through the\n"
      "cursor, a marker at its hit, and the value there printed.\n"
      "A series (--series): Space plays or pauses, . and , step, L loops, ] and [ double or\n"
      "halve the rate.");
  // The field's name is checked when the volume is made (a failure, status 1, as a bad file).
  app.add_option("--field", o.field,
                 "built-in volume: " + std::string(fleet::cli::kFieldKinds) + " (default tangle)")
      ->type_name("NAME");
  app.add_option("--size", o.size, "samples per axis of the built-in volume (default 128)")
      ->check(integer_in(2, 2048))
      ->type_name("N");
  app.add_option("--volume", o.volume_path, "read the volume from a VTK XML image file instead")
      ->type_name("FILE.vti");
  app.add_option("--series", o.series_path,
                 "play a series of volumes instead (a .pvd, a numbered pattern such as "
                 "'ct_%03d.nii.gz', a 4D NIfTI, raw steps with a sidecar); keys: Space plays or "
                 "pauses, . and , step, L loops, ] and [ double or halve the rate")
      ->type_name("SERIES");
  app.add_option("--fps", o.fps, "a series' steps a second while it plays (default 10)")
      ->check(number_above(0, 240))
      ->type_name("N");
  app.add_option("--iso", o.iso,
                 "initial iso value (default: the field's suggested one / mid-range)")
      ->check(finite_number())
      ->type_name("V");
  app.add_option("--opacity", o.opacity,
                 "surface opacity in (0, 1] (default 1; < 1 uses depth peeling)")
      ->check(number_above(0, 1))
      ->type_name("A");
  app.add_option("--stride", o.stride,
                 "stride of the surface shown at once for a new iso value (default 4; 1 = full "
                 "resolution at once, no background refinement)")
      ->check(integer_in(1, 64))
      ->type_name("K");
  app.add_option("--budget", o.budget_ms,
                 "instead of --stride, the finest factor (1, 2, 4, 8) predicted to fit MS "
                 "milliseconds (e.g. 11.1), from timings on this machine")
      ->check(number_above(0, 10000))
      ->type_name("MS");
  app.add_option("--width", o.width, "window width (default 1280; each eye gets half)")
      ->check(integer_in(16, 8192))
      ->type_name("W");
  app.add_option("--height", o.height, "window height (default 640)")
      ->check(integer_in(16, 8192))
      ->type_name("H");
  app.add_option("--frames", o.frames,
                 "render N frames, then exit (default: until the window closes)")
      ->check(integer_in(1, 100000000))
      ->type_name("N");
  app.add_flag("--sweep", o.sweep,
               "with --frames: move the iso value every frame for the first half, then hold it, "
               "and report the iso-change-to-screen latency");
  app.add_option("--screenshot", o.screenshot, "write the last frame (needs --frames)")
      ->type_name("FILE.png");
  app.add_option("--threads", o.threads, "Fleet's SMP threads (default: all)")
      ->check(integer_in(0, 1024))
      ->type_name("N");
  app.add_flag("--quiet", o.quiet, "print only the summary, not every frame");
  app.add_flag("--slice", o.slice,
               "start in slice mode (a plane through the volume's centre, normal +z); with "
               "--sweep the plane moves instead of the iso value");
  app.add_flag("--slice-with-surface", o.slice_with_surface,
               "in slice mode, show the isosurface too (key I)");
  fleet::cli::add_parsed_option(
      app, "--pointer", o.pointer,
      [](const std::string& text) {
        const auto comma = text.find(',');
        std::size_t used = 0;
        std::array<double, 2> xy{};
        try {
          if (comma == std::string::npos) throw std::invalid_argument("no comma");
          xy[0] = std::stod(text.substr(0, comma), &used);
          if (used != comma) throw std::invalid_argument("x");
          xy[1] = std::stod(text.substr(comma + 1), &used);
          if (used != text.size() - comma - 1) throw std::invalid_argument("y");
        } catch (const std::exception&) {
          throw usage_error("--pointer: needs X,Y (window pixels from the top left)");
        }
        if (!(xy[0] >= 0) || !(xy[1] >= 0) || !std::isfinite(xy[0]) || !std::isfinite(xy[1]))
          throw usage_error("--pointer: needs X,Y >= 0 (window pixels from the top left)");
        return std::optional<std::array<double, 2>>(xy);
      },
      "a fixed mouse pointer for scripted runs (window pixels from the top left): its ray's "
      "hit and the value there are printed")
      ->type_name("X,Y");
}

/// The checks across options, after parsing. @throw usage_error.
void check(const options& o) {
  if (!o.screenshot.empty()) {
    if (o.frames == 0) throw usage_error("--screenshot needs --frames N");
    const std::filesystem::path p(o.screenshot);
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext != ".png") throw usage_error("--screenshot writes PNG: the name must end in .png");
    const auto dir = p.parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir)) {
      throw usage_error("--screenshot: folder '" + dir.string() + "' does not exist");
    }
  }
  if (o.sweep && o.frames < 4) throw usage_error("--sweep needs --frames N with N >= 4");
  if (!o.series_path.empty()) {
    if (!o.volume_path.empty()) throw usage_error("--series and --volume: give one of them");
    // The session holds a series' samples; slices and picks need a volume of their own.
    if (o.slice) throw usage_error("--slice is not offered with --series");
    if (o.pointer) throw usage_error("--pointer is not offered with --series");
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// CPU time of the whole process (every thread: Fleet's and Mesa's rasterizer threads), in ms.
// On a shared machine it is the steadier measure of the work a frame takes.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

/// ", on the stride-k surface" for a pick on a coarse surface (k > 1), else nothing.
std::string stride_note(int k) {
  return k > 1 ? ", on the stride-" + std::to_string(k) + " surface" : std::string();
}

double ms_since(clock_type::time_point t) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t).count();
}

// The head: orbiting the volume's centre at a distance, yaw from the keys; two eyes on the
// head's x axis, parallel view directions, symmetric frusta (a VR runtime would hand over its
// own, off-axis, matrices instead).
struct head {
  std::array<double, 3> centre{0, 0, 0};
  double distance = 2.2, height = 0.35, yaw = 0.0, ipd = 0.064;
  double fovy = 50.0, near_plane = 0.05, far_plane = 50.0;

  mat4 view(double eye_offset) const {
    // Eye position on a circle around the centre, looking at the centre level with it.
    const double ex = centre[0] + distance * std::sin(yaw);
    const double ez = centre[2] + distance * std::cos(yaw);
    const double ey = centre[1] + height;
    // Right vector (horizontal), forward towards the centre (projected, slightly down).
    double f[3] = {centre[0] - ex, centre[1] - ey, centre[2] - ez};
    const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (double& c : f) c /= fl;
    double s[3] = {-f[2], 0, f[0]};  // f x (0, 1, 0)
    const double sl = std::sqrt(s[0] * s[0] + s[2] * s[2]);
    s[0] /= sl, s[2] /= sl;
    const double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2],
                         s[0] * f[1] - s[1] * f[0]};
    const double e[3] = {ex + s[0] * eye_offset, ey, ez + s[2] * eye_offset};
    auto dot = [](const double* a, const double* b) {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    return {s[0], u[0], -f[0], 0, s[1],       u[1],       -f[1],     0,
            s[2], u[2], -f[2], 0, -dot(s, e), -dot(u, e), dot(f, e), 1};
  }
  mat4 projection(double aspect) const {
    const double t = 1.0 / std::tan(fovy * M_PI / 360.0);
    const double n = near_plane, fa = far_plane;
    return {t / aspect,
            0,
            0,
            0,
            0,
            t,
            0,
            0,
            0,
            0,
            -(fa + n) / (fa - n),
            -1,
            0,
            0,
            -2 * fa * n / (fa - n),
            0};
  }
};

mat4 mul(const mat4& a, const mat4& b) {
  mat4 m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) m[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return m;
}

// Reads the framebuffer and writes it as PNG, to a temporary name first: a failed write leaves
// no file behind.
void write_screenshot(const std::string& path, int w, int h) {
  vtkNew<vtkUnsignedCharArray> pixels;
  pixels->SetNumberOfComponents(3);
  pixels->SetNumberOfTuples(vtkIdType(w) * h);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, pixels->GetPointer(0));
  if (glGetError() != GL_NO_ERROR) throw fleet::error("cannot read the framebuffer back");
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(pixels);
  const std::string tmp = path + ".tmp-fleet-host.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(image);
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(tmp, ec) ||
      std::filesystem::file_size(tmp, ec) == 0) {
    std::filesystem::remove(tmp, ec);
    throw fleet::error("cannot write '" + path + "'");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw fleet::error("cannot write '" + path + "': " + ec.message());
  }
}

struct app_state {
  double iso = 0, step = 0, lo = 0, hi = 1;
#if FLEET_HOST_SERIES
  fleet::host::series_player* player = nullptr;  // --series: the keys that play it
#endif
  bool changed = false;
  double yaw = 0;
  bool translucent = false;
  bool toggled_opacity = false;
  // Slice mode: the plane through the volume's centre moved by offset along its normal, the
  // normal +z tilted by tilt_x about x, then tilt_y about y (radians).
  bool slice = false, slice_with_surface = false;
  double offset = 0, offset_step = 0, offset_limit = 1, tilt_x = 0, tilt_y = 0;
  bool plane_changed = false;

  std::array<double, 3> normal() const {
    const double cx = std::cos(tilt_x), sx = std::sin(tilt_x);
    const double cy = std::cos(tilt_y), sy = std::sin(tilt_y);
    // Rx then Ry applied to (0, 0, 1).
    return {sy * cx, -sx, cy * cx};
  }
  void move_plane(double d) {
    offset = std::clamp(offset + d, -offset_limit, offset_limit);
    plane_changed = true;
  }
};

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto* s = static_cast<app_state*>(glfwGetWindowUserPointer(w));
#if FLEET_HOST_SERIES
  if (s->player) {
    switch (key) {
      case GLFW_KEY_SPACE:
        if (action == GLFW_PRESS) s->player->toggle_play();
        return;
      case GLFW_KEY_PERIOD: s->player->step_by(1); return;
      case GLFW_KEY_COMMA: s->player->step_by(-1); return;
      case GLFW_KEY_L:
        if (action == GLFW_PRESS) s->player->toggle_loop();
        return;
      case GLFW_KEY_RIGHT_BRACKET: s->player->faster(); return;
      case GLFW_KEY_LEFT_BRACKET: s->player->slower(); return;
      case GLFW_KEY_S:
      case GLFW_KEY_I: return;  // no slice mode with a series
      default: break;
    }
  }
#endif
  double d = 0;
  switch (key) {
    case GLFW_KEY_UP: d = s->step; break;
    case GLFW_KEY_DOWN: d = -s->step; break;
    case GLFW_KEY_PAGE_UP: d = 10 * s->step; break;
    case GLFW_KEY_PAGE_DOWN: d = -10 * s->step; break;
    case GLFW_KEY_S:
      if (action == GLFW_PRESS) {
        s->slice = !s->slice;
        s->plane_changed = true;
      }
      return;
    case GLFW_KEY_I:
      if (action == GLFW_PRESS) s->slice_with_surface = !s->slice_with_surface;
      return;
    case GLFW_KEY_T: s->tilt_x += M_PI / 36, s->plane_changed = true; return;
    case GLFW_KEY_G: s->tilt_x -= M_PI / 36, s->plane_changed = true; return;
    case GLFW_KEY_F: s->tilt_y -= M_PI / 36, s->plane_changed = true; return;
    case GLFW_KEY_H: s->tilt_y += M_PI / 36, s->plane_changed = true; return;
    case GLFW_KEY_LEFT: s->yaw -= 0.05; return;
    case GLFW_KEY_RIGHT: s->yaw += 0.05; return;
    case GLFW_KEY_O:
      if (action == GLFW_PRESS) s->toggled_opacity = true;
      return;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); return;
    default: return;
  }
  if (s->slice) {  // the arrows and pages move the plane in slice mode
    const bool page = key == GLFW_KEY_PAGE_UP || key == GLFW_KEY_PAGE_DOWN;
    const bool up = key == GLFW_KEY_UP || key == GLFW_KEY_PAGE_UP;
    s->move_plane((up ? 1 : -1) * (page ? 10 : 1) * s->offset_step);
    return;
  }
  s->iso = std::clamp(s->iso + d, s->lo, s->hi);
  s->changed = true;
}

void on_scroll(GLFWwindow* w, double, double dy) {
  auto* s = static_cast<app_state*>(glfwGetWindowUserPointer(w));
  if (s->slice) {
    s->move_plane(dy * s->offset_step);
    return;
  }
  s->iso = std::clamp(s->iso + dy * s->step, s->lo, s->hi);
  s->changed = true;
}

// The ray from eye @p e through framebuffer pixel (px, py) (y up) as a controller pose: its
// translation the eye's position, its -z axis the ray (the eye's symmetric perspective of
// vertical angle @p fovy_deg).
mat4 pointer_pose(const fleet::render::eye& e, double fovy_deg, double px, double py) {
  const auto& vp = e.viewport;
  const double nx = 2 * (px - vp[0]) / vp[2] - 1, ny = 2 * (py - vp[1]) / vp[3] - 1;
  const double t = std::tan(fovy_deg * M_PI / 360.0), aspect = double(vp[2]) / vp[3];
  const std::array<double, 3> d_eye{nx * t * aspect, ny * t, -1};
  // World = R^T eye (R the view's rotation, rows of the upper 3x3); position = -R^T t.
  const mat4& v = e.view;
  std::array<double, 3> d{}, pos{};
  for (int a = 0; a < 3; ++a) {
    d[a] = v[a * 4 + 0] * d_eye[0] + v[a * 4 + 1] * d_eye[1] + v[a * 4 + 2] * d_eye[2];
    pos[a] = -(v[a * 4 + 0] * v[12] + v[a * 4 + 1] * v[13] + v[a * 4 + 2] * v[14]);
  }
  auto unit = [](std::array<double, 3> u) {
    const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    return std::array<double, 3>{u[0] / l, u[1] / l, u[2] / l};
  };
  const auto z = unit({-d[0], -d[1], -d[2]});
  const std::array<double, 3> up{v[1], v[5], v[9]};  // the eye's +y in the world
  const auto x = unit({up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2],
                       up[0] * z[1] - up[1] * z[0]});
  const std::array<double, 3> y{z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                                z[0] * x[1] - z[1] * x[0]};
  return {x[0], x[1], x[2], 0, y[0], y[1], y[2], 0, z[0], z[1], z[2], 0, pos[0], pos[1], pos[2], 1};
}

int run(const options& o) {
  if (o.threads > 0) fleet::smp::set_num_threads(o.threads);
  // The volume first: a bad file is reported before any window opens.
#if FLEET_HOST_SERIES
  std::unique_ptr<fleet::host::series_player> player;
#endif
  fleet::host::loaded_volume vol = [&] {
    if (o.series_path.empty())
      return o.volume_path.empty() ? fleet::host::load_generated(o.field, o.size)
                                   : fleet::host::load_vti(o.volume_path);
    fleet::host::loaded_volume v;
#if FLEET_HOST_SERIES
    player = std::make_unique<fleet::host::series_player>(o.series_path, o.fps,
                                                          o.budget_ms / 1000.0);
    v.view = player->layout();  // the placement only: the session holds the samples
    v.lo = player->lo();
    v.hi = player->hi();
    v.iso = player->suggested_iso();
    v.description = player->description();
    return v;
#else
    throw fleet::error("this build of fleet-host reads no series (no volume readers)");
#endif
  }();

  if (!glfwInit()) {
    std::fprintf(stderr, "fleet-host: cannot open a window (no display?)\n");
    return kExitNoDisplay;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 2);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  glfwWindowHint(GLFW_ALPHA_BITS, 8);
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "fleet-host", nullptr, nullptr);
  if (window == nullptr) {
    std::fprintf(stderr, "fleet-host: cannot create an OpenGL 3.2 core-profile window\n");
    glfwTerminate();
    return kExitNoDisplay;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);  // measure frame times, not the display's refresh
  glewExperimental = GL_TRUE;
  if (glewInit() != GLEW_OK) {
    std::fprintf(stderr, "fleet-host: cannot load the OpenGL entry points\n");
    glfwDestroyWindow(window);
    glfwTerminate();
    return kExitNoDisplay;
  }
  while (glGetError() != GL_NO_ERROR) {
  }  // glewInit on a core profile leaves GL_INVALID_ENUM behind
  std::printf("fleet-host: OpenGL %s (%s); volume %s\n", glGetString(GL_VERSION),
              glGetString(GL_RENDERER), vol.description.c_str());

  int status = 0;
  {
    app_state st;
    st.iso = o.iso.value_or(vol.iso);
    st.lo = vol.lo;
    st.hi = vol.hi;
    st.step = (vol.hi - vol.lo) / 200.0;
    st.translucent = o.opacity < 1.0;
    st.slice = o.slice;
    st.slice_with_surface = o.slice_with_surface;
#if FLEET_HOST_SERIES
    st.player = player.get();
#endif
    glfwSetWindowUserPointer(window, &st);
    glfwSetKeyCallback(window, on_key);
    glfwSetScrollCallback(window, on_scroll);

    // World placement: the volume's bounding box decides the head's distance and the floor.
    const fleet::volume_view& v = vol.view;
    std::array<double, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      const double x0 = v.origin[a] + double(v.extent_begin[a]) * v.spacing[a];
      const double x1 = x0 + double(v.dims[a] - 1) * v.spacing[a];
      lo[a] = std::min(x0, x1);
      hi[a] = std::max(x0, x1);
    }
    double radius = 0;
    head hd;
    for (int a = 0; a < 3; ++a) {
      hd.centre[a] = (lo[a] + hi[a]) / 2;
      radius += (hi[a] - lo[a]) * (hi[a] - lo[a]) / 4;
    }
    radius = std::sqrt(radius);
    st.offset_limit = radius;
    st.offset_step = radius / 100;
    st.plane_changed = st.slice;
    hd.distance = 2.6 * radius;
    hd.height = 0.4 * radius;
    hd.ipd = 0.064 * radius / 0.5;  // a unit-sized volume seen as if it were a metre across
    hd.near_plane = 0.02 * radius;
    hd.far_plane = 40 * radius;

    fleet::host::host_scene scene(float(hd.centre[1] - radius * 0.9), float(3 * radius),
                                  float(radius / 4));
    const std::array<float, 3> towards_light{0.4f, 1.0f, 0.7f};
    scene.set_light_direction(towards_light);

    vtkNew<vtkPolyData> surface;
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(surface);
    mapper->ScalarVisibilityOff();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.95, 0.85, 0.7);
    actor->GetProperty()->SetSpecular(0.2);
    actor->GetProperty()->SetOpacity(st.translucent ? (o.opacity < 1 ? o.opacity : 0.5) : 1.0);

    // The slice: its cut's data (the scalars) through a lookup table over the volume's range,
    // unlit so that the colour is the table's.
    vtkNew<vtkPolyData> slice_poly;
    vtkNew<vtkLookupTable> lut;
    lut->SetHueRange(0.667, 0.0);
    lut->SetTableRange(vol.lo, vol.hi);
    lut->Build();
    vtkNew<vtkPolyDataMapper> slice_mapper;
    slice_mapper->SetInputData(slice_poly);
    slice_mapper->SetLookupTable(lut);
    slice_mapper->SetScalarRange(vol.lo, vol.hi);
    slice_mapper->SetScalarModeToUsePointData();
    slice_mapper->ScalarVisibilityOn();
    vtkNew<vtkActor> slice_actor;
    slice_actor->SetMapper(slice_mapper);
    slice_actor->GetProperty()->LightingOff();
    slice_actor->VisibilityOff();

    fleet::render::external_renderer renderer;
    renderer.initialize();
    renderer.add_prop(actor);
    renderer.add_prop(slice_actor);
    // The mouse's ray picks on the volume as drawn (switched to the coarse surface's view while
    // that is shown, below); a series' samples are the session's: no picks then.
    const bool series = !o.series_path.empty();
    if (!series) renderer.set_pick_volume(vol.view);
    renderer.set_depth_peeling(true, 8, 0.0);
    // The host's light, handed to VTK: one sun-like directional light, as the host shades with.
    fleet::render::host_light sun;
    sun.positional = false;
    sun.position = {towards_light[0], towards_light[1], towards_light[2]};
    renderer.set_lights({sun});

    // The surface session (row min/max of each level computed here, before the first frame).
    const std::unique_ptr<fleet::progressive_contour> session =
        series ? nullptr : fleet::host::make_session(vol.view, o.stride, o.budget_ms / 1000.0);
    // The slice session, made when slice mode is first entered.
    std::unique_ptr<fleet::slice_session> slicer;
    std::array<double, 3> plane_origin{}, plane_normal{0, 0, 1};
    std::vector<double> slice_latency, slice_full_latency;
    long slice_cuts = 0, slice_triangles = 0;
    int slice_rate = 0;
    std::optional<fleet::render::controller_hit> last_hit;
    int last_hit_rate = 1;  // the sample rate of the surface it was picked on
    long pointer_reports = 0;
    double requested_iso = std::nan("");
    fleet::sample_rate shown_rate{0, 0, 0};
    fleet::sample_rate picked_rate{1, 1, 1};  // of the pick volume the renderer holds
    int low_rate = 0;
    long mesh_triangles = 0;
    std::vector<double> step_latency, step_extract;  // a series: each new step's surface
    std::vector<double> steady_frames, lowres_latency, fullres_latency, upgrade_latency,
        lowres_extract, fullres_extract, upgrade_extract, steady_cpu;
    long full_triangles = 0, low_triangles = 0;
    clock_type::time_point change_time = clock_type::now();
    // The start of the frame that asked for the newest value: a full-resolution surface that
    // arrives later is timed from there.
    clock_type::time_point request_time = change_time;
    const long sweep_end = o.frames / 2;

    // The host's frame: its background and scene for each eye, then (with_vtk) Fleet's surface.
    auto draw_frame = [&](const std::array<fleet::render::eye, 2>& eyes, int fbw, int fbh,
                          bool with_vtk) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fbw, fbh);
      glDisable(GL_SCISSOR_TEST);
      glClearColor(0.08f, 0.09f, 0.12f, 1.0f);
      glClearDepth(1.0);
      glDepthMask(GL_TRUE);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      for (const auto& e : eyes) {
        glViewport(e.viewport[0], e.viewport[1], e.viewport[2], e.viewport[3]);
        scene.draw(mul(e.projection, e.view));
      }
      if (with_vtk) {
        renderer.render(std::span<const fleet::render::eye>(eyes));
      }
      glFinish();  // the frame is on screen (software GL: drawn) only once the GPU is done
    };
    std::array<fleet::render::eye, 2> last_eyes;
    int last_fbw = 1, last_fbh = 1;

    for (long frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
      if (glfwWindowShouldClose(window)) break;
      const auto t0 = clock_type::now();
      const double cpu0 = process_cpu_ms();
      glfwPollEvents();
      if (o.sweep) {
        // Scripted: the value moves every frame in the first half, then holds.
        if (frame >= 1 && frame <= sweep_end) {
          if (st.slice) {
            st.move_plane(2 * st.offset_step * ((frame / 20) % 2 ? -1 : 1));
          } else {
            st.iso = std::clamp(st.iso + st.step * ((frame / 20) % 2 ? -1 : 1), st.lo, st.hi);
            st.changed = true;
          }
        }
      }
      if (st.changed) {
        change_time = t0;
        st.changed = false;
      }
      if (st.toggled_opacity) {
        st.translucent = !st.translucent;
        actor->GetProperty()->SetOpacity(st.translucent ? (o.opacity < 1 ? o.opacity : 0.5) : 1.0);
        st.toggled_opacity = false;
      }
      // A new value: its surface now, at the session's preview factor (or full resolution).
      // Otherwise the newest value's full-resolution surface, once the session has it.
      double extract_ms = 0;
      std::optional<fleet::interactive_result> result;
      bool upgrade = false;
#if FLEET_HOST_SERIES
      if (series) {
        // The frame's step (play advances it at the rate) and, if it or the value changed, its
        // surface, extracted here by the session from the samples it prefetched.
        const auto te = clock_type::now();
        if (auto r = player->update(st.iso, t0)) {
          extract_ms = ms_since(te);
          fleet::interactive_result ir;
          ir.generation = r->generation;
          ir.value = r->value;
          ir.rate = r->rate;
          ir.stats = r->stats;
          ir.mesh = std::move(r->mesh);
          result = std::move(ir);
        }
        requested_iso = st.iso;
      } else
#endif
      if (!(st.iso == requested_iso)) {
        const auto te = clock_type::now();
        result = session->request(st.iso);
        extract_ms = ms_since(te);
        requested_iso = st.iso;
        request_time = frame == 0 ? t0 : change_time;
      } else if ((result = session->poll())) {
        upgrade = true;
        extract_ms = result->stats.seconds_total * 1e3;  // on the session's thread
      }
      const bool new_surface = result.has_value();
      // Slice mode: a moved plane is asked of the slice session (it never waits); whatever cut
      // it has finished since is shown (never an older plane than one shown).
      if (st.slice && !slicer && !series) {
        slicer = fleet::host::make_slice_session(vol.view, o.stride, o.budget_ms / 1000.0);
      }
      slice_actor->SetVisibility(st.slice ? 1 : 0);
      actor->SetVisibility(!st.slice || st.slice_with_surface ? 1 : 0);
      if (st.slice && st.plane_changed) {
        plane_normal = st.normal();
        for (int a = 0; a < 3; ++a) plane_origin[a] = hd.centre[a] + st.offset * plane_normal[a];
        slicer->request(plane_origin, plane_normal);
        st.plane_changed = false;
      }
      if (slicer) {
        if (auto cut = slicer->latest()) {
          fleet::host::show(slice_poly, cut->mesh);
          ++slice_cuts;
          (cut->full_resolution() ? slice_full_latency : slice_latency)
              .push_back(cut->latency_seconds * 1e3);
          if (!cut->full_resolution()) slice_rate = cut->rate[0];
          slice_triangles = long(cut->stats.cells);
        }
      }
      renderer.set_pick_surface(actor->GetVisibility() ? std::optional<double>(st.iso)
                                                       : std::nullopt);
      renderer.set_pick_plane(st.slice ? std::optional<fleet::render::pick_plane_spec>(
                                             fleet::render::pick_plane_spec{plane_origin,
                                                                            plane_normal})
                                       : std::nullopt);
      if (result) {
        fleet::host::show(surface, result->mesh);
        shown_rate = result->rate;
        mesh_triangles = long(result->stats.cells);
        if (result->full_resolution()) {
          full_triangles = mesh_triangles;
        } else {
          low_triangles = mesh_triangles;
          low_rate = result->rate[0];
        }
        result->mesh.reset();  // the poly data holds it now
      }
      // The pointer picks the surface drawn: while a coarse one is shown, on the strided view
      // the session extracted it from (so the hit lies on its triangles); the slice's values,
      // in slice mode, at full resolution.
      const fleet::sample_rate pick_rate =
          st.slice ? fleet::sample_rate{1, 1, 1} : shown_rate;
      if (!series && pick_rate != picked_rate && pick_rate[0] > 0) {
        renderer.set_pick_volume(pick_rate == fleet::sample_rate{1, 1, 1}
                                     ? vol.view
                                     : fleet::strided_view(vol.view, pick_rate));
        picked_rate = pick_rate;
      }
      hd.yaw = st.yaw;
      int fbw = 0, fbh = 0;
      glfwGetFramebufferSize(window, &fbw, &fbh);
      const int eye_w = std::max(1, fbw / 2);
      const double aspect = double(eye_w) / std::max(1, fbh);
      std::array<fleet::render::eye, 2> eyes;
      for (int e = 0; e < 2; ++e) {
        eyes[e].view = hd.view((e == 0 ? -0.5 : 0.5) * hd.ipd);
        eyes[e].projection = hd.projection(aspect);
        eyes[e].viewport = {e * eye_w, 0, eye_w, std::max(1, fbh)};
      }
      // The mouse as the controller: the ray from the eye under the cursor through it.
      {
        std::optional<std::array<double, 2>> cursor = o.pointer;
        if (!cursor && glfwGetWindowAttrib(window, GLFW_HOVERED)) {
          double cx = 0, cy = 0;
          glfwGetCursorPos(window, &cx, &cy);
          cursor = std::array<double, 2>{cx, cy};
        }
        if (cursor) {
          int ww = 1, wh = 1;
          glfwGetWindowSize(window, &ww, &wh);
          const double px = (*cursor)[0] * fbw / std::max(1, ww);
          const double py = fbh - (*cursor)[1] * fbh / std::max(1, wh);
          const auto& e = eyes[px >= eye_w ? 1 : 0];
          renderer.set_controller_pose(pointer_pose(e, hd.fovy, px, py));
        } else {
          renderer.set_controller_pose(std::nullopt);
        }
        const auto h = renderer.last_hit();
        const bool moved = h.has_value() != last_hit.has_value() ||
                           (h && (h->position != last_hit->position || h->value != last_hit->value));
        if (moved && h) {
          ++pointer_reports;
          const bool plane = h->what == fleet::render::controller_hit::target::plane;
          last_hit_rate = plane ? 1 : picked_rate[0];
          if (!o.quiet)
            std::printf("pointer: %s at (%.4g, %.4g, %.4g), value %.6g%s\n",
                        plane ? "slice" : "surface", h->position[0], h->position[1],
                        h->position[2], h->value, stride_note(last_hit_rate).c_str());
        }
        last_hit = h;
      }
      scene.set_marker({float(hd.centre[0] + 0.7 * radius), float(hd.centre[1] - 0.3 * radius),
                        float(hd.centre[2] + 0.9 * radius)},
                       float(radius * 0.15), float(frame) * 0.02f);

      // The host's frame: its background and scene for each eye, then Fleet's surface.
      const auto tr = clock_type::now();
      draw_frame(eyes, fbw, fbh, true);
      const double render_ms = ms_since(tr);
      const double frame_ms = ms_since(t0);
      const double frame_cpu_ms = process_cpu_ms() - cpu0;
      last_eyes = eyes;
      last_fbw = fbw;
      last_fbh = fbh;
      const bool last = o.frames != 0 && frame + 1 == o.frames;
      if (last && !o.screenshot.empty()) {
        write_screenshot(o.screenshot, fbw, fbh);
      }
      glfwSwapBuffers(window);

      // Latency: from the iso change (the start of the frame that saw it) to its surface on
      // screen; for the full-resolution surface that replaces a low-resolution one, from the
      // start of the frame that asked for the value it shows (the value held since).
      double latency = -1;
      if (new_surface && frame > 0 && series) {
        // A series: from the start of the frame that asked for the step to it on screen.
        latency = ms_since(t0);
        step_latency.push_back(latency);
        step_extract.push_back(extract_ms);
      } else if (new_surface && frame > 0) {
        if (upgrade) {
          latency = ms_since(request_time);
          upgrade_latency.push_back(latency);
          upgrade_extract.push_back(extract_ms);
        } else {
          latency = ms_since(change_time);
          if (shown_rate == fleet::sample_rate{1, 1, 1}) {
            fullres_latency.push_back(latency);
            fullres_extract.push_back(extract_ms);
          } else {
            lowres_latency.push_back(latency);
            lowres_extract.push_back(extract_ms);
          }
        }
      } else if (!new_surface && frame > 0) {
        steady_frames.push_back(frame_ms);
        steady_cpu.push_back(frame_cpu_ms);
      }
      if (!o.quiet) {
        std::printf(
            "frame %ld: iso %.4g, %s k=%d, %ld triangles, extract %.2f ms, draw %.2f ms, "
            "frame %.2f ms (cpu %.2f ms)",
            frame, st.iso, shown_rate == fleet::sample_rate{1, 1, 1} ? "full" : "low-res",
            shown_rate[0], mesh_triangles, extract_ms, render_ms, frame_ms, frame_cpu_ms);
        if (latency >= 0)
          std::printf(series ? ", step to screen %.2f ms" : ", iso change to screen %.2f ms",
                      latency);
#if FLEET_HOST_SERIES
        if (series)
          std::printf(", step %lld/%lld%s", static_cast<long long>(player->step()),
                      static_cast<long long>(player->steps()),
                      player->playing() ? "" : " (paused)");
#endif
        std::printf("\n");
      }
    }
    // Baselines in the same run (--frames only): the same frame with the surface hidden (the
    // host's scene plus the external renderer's fixed cost: state, copies in and out), and the
    // host's scene alone.
    std::vector<double> hidden_frames, host_frames;
    if (o.frames != 0 && !glfwWindowShouldClose(window)) {
      actor->VisibilityOff();
      for (int i = 0; i < 6; ++i) {
        for (bool with_vtk : {true, false}) {
          const auto tb = clock_type::now();
          draw_frame(last_eyes, last_fbw, last_fbh, with_vtk);
          if (i > 0) (with_vtk ? hidden_frames : host_frames).push_back(ms_since(tb));
          glfwSwapBuffers(window);
        }
      }
      actor->VisibilityOn();
    }
    std::printf("fleet-host: 2 eyes of %dx%d, %s surface (%ld triangles at full resolution",
                std::max(1, o.width / 2), o.height, st.translucent ? "translucent" : "opaque",
                full_triangles);
    if (low_triangles > 0) std::printf(", %ld at stride %d", low_triangles, low_rate);
    std::printf(")\n");
#if FLEET_HOST_SERIES
    if (series)
      std::printf("  series: %lld steps, %lld advanced at %.3g steps/s (%s, %s), %lld surfaces "
                  "shown, %lld of them prefetched, %llu step reads\n",
                  static_cast<long long>(player->steps()),
                  static_cast<long long>(player->steps_advanced()), player->rate(),
                  player->playing() ? "playing" : "paused",
                  player->looping() ? "looping" : "not looping",
                  static_cast<long long>(player->surfaces()),
                  static_cast<long long>(player->held_hits()),
                  static_cast<unsigned long long>(player->loads()));
    if (series && !step_latency.empty())
      std::printf("  step to surface on screen: median %.2f ms (extract %.2f ms) over %zu steps\n",
                  median(step_latency), median(step_extract), step_latency.size());
#endif
    if (!steady_frames.empty()) {
      std::printf(
          "  frame time, surface unchanged: median %.2f ms (process cpu %.2f ms) over %zu frames\n",
          median(steady_frames), median(steady_cpu), steady_frames.size());
    }
    if (!hidden_frames.empty()) {
      std::printf(
          "  same frame, surface hidden: median %.2f ms; host scene alone: median %.2f ms\n",
          median(hidden_frames), median(host_frames));
    }
    if (!lowres_latency.empty()) {
      std::printf(
          "  iso change to surface on screen, low resolution: median %.2f ms (extract %.2f ms) "
          "over %zu changes\n",
          median(lowres_latency), median(lowres_extract), lowres_latency.size());
    }
    if (!fullres_latency.empty()) {
      std::printf(
          "  iso change to surface on screen, full resolution: median %.2f ms (extract %.2f ms) "
          "over %zu changes\n",
          median(fullres_latency), median(fullres_extract), fullres_latency.size());
    }
    if (!upgrade_latency.empty()) {
      std::printf(
          "  value held to full-resolution surface on screen: median %.2f ms (extract %.2f ms, "
          "in the background) over %zu\n",
          median(upgrade_latency), median(upgrade_extract), upgrade_latency.size());
    } else if (o.sweep && low_triangles > 0) {
      std::printf("  value held: its full-resolution surface had not arrived when the run ended "
                  "(%ld frames held; more --frames give the background extraction longer)\n",
                  o.frames - 1 - sweep_end);
    }
    if (slice_cuts > 0) {
      // A frame that finds both cuts of a plane done shows only the full one.
      std::printf("  slice: %ld cuts shown (the last %ld triangles); plane request to cut ready:",
                  slice_cuts, slice_triangles);
      if (!slice_latency.empty())
        std::printf(" coarse (k=%d) median %.2f ms over %zu,", slice_rate, median(slice_latency),
                    slice_latency.size());
      std::printf(" full resolution median %.2f ms over %zu\n", median(slice_full_latency),
                  slice_full_latency.size());
    }
    if (last_hit) {
      std::printf("  pointer: %s at (%.4g, %.4g, %.4g), value %.6g%s (%ld changes)\n",
                  last_hit->what == fleet::render::controller_hit::target::plane ? "slice"
                                                                                 : "surface",
                  last_hit->position[0], last_hit->position[1], last_hit->position[2],
                  last_hit->value, stride_note(last_hit_rate).c_str(), pointer_reports);
    } else if (o.pointer) {
      std::printf("  pointer: nothing under it\n");
    }
    if (!o.screenshot.empty()) std::printf("  wrote %s\n", o.screenshot.c_str());
    // The renderer, the scene and their GL objects go while the context is still current.
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  options o;
  fleet::cli::app app("", "fleet-host");
  add_options(app, o);
  if (const auto status = fleet::cli::parse_command_line(app, argc, argv)) return *status;
  try {
    check(o);
  } catch (const usage_error& e) {
    return fleet::cli::report_usage_error("fleet-host", e.what());
  }
  try {
    return run(o);
  } catch (const fleet::error& e) {
    std::fprintf(stderr, "fleet-host: %s\n", e.what());
    return kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet-host: %s\n", e.what());
    return kExitError;
  }
}
