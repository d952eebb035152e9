#include "importers/borealtc.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/parallel.h"
#include "triallog/writer.h"

namespace lagr::importers {
namespace fs = std::filesystem;
namespace tl = triallog;

namespace {

// The Husky A200 (Clearpath's published geometry; the dataset gives none): the ROS driver's wheel
// separation and radius, and its front bumper 0.239 m ahead of the front axle (0.99 m long, 0.512
// m wheelbase). Only the odometry uses the track.
constexpr double kTrackM = 0.555;
constexpr double kWheelRadiusM = 0.1651;
constexpr double kBumperFrontM = 0.239;
// Full scales (sample = value / range, clipped at +-1 and counted): bounds that hold the whole
// published copy (|w| < 1.3 rad/s, |a| < 141 m/s^2 in impacts, currents < 35 A, speeds < 0.8
// m/s) with margin; they scale the stored floats only, the features are scale-free per window.
constexpr double kGyroRange = 8.7266;     // 500 deg/s
constexpr double kAccelRange = 156.9064;  // 16 g
constexpr double kCurrentRange = 40;
constexpr double kSpeedRange = 2;

struct Channel {
  const char* column;  // CSV column
  const char* name;    // signal name in the log
  const char* type;
  const char* unit;
  double range;
  std::array<double, 3> axis;
};
const std::vector<Channel>& ImuChannels() {
  static const std::vector<Channel> c = {
      {"wx", "imu-wx", "IMU-gyro", "rad/s", kGyroRange, {1, 0, 0}},
      {"wy", "imu-wy", "IMU-gyro", "rad/s", kGyroRange, {0, 1, 0}},
      {"wz", "imu-wz", "IMU-gyro", "rad/s", kGyroRange, {0, 0, 1}},
      {"ax", "imu-ax", "IMU-accel", "m/s^2", kAccelRange, {1, 0, 0}},
      {"ay", "imu-ay", "IMU-accel", "m/s^2", kAccelRange, {0, 1, 0}},
      {"az", "imu-az", "IMU-accel", "m/s^2", kAccelRange, {0, 0, 1}}};
  return c;
}
const std::vector<Channel>& WheelChannels() {
  static const std::vector<Channel> c = {
      {"curL", "cur-left", "motor-current", "A", kCurrentRange, {1, 0, 0}},
      {"curR", "cur-right", "motor-current", "A", kCurrentRange, {1, 0, 0}},
      {"velL", "vel-left", "wheel-speed", "m/s", kSpeedRange, {1, 0, 0}},
      {"velR", "vel-right", "wheel-speed", "m/s", kSpeedRange, {1, 0, 0}}};
  return c;
}

std::vector<std::string> Columns(const std::vector<Channel>& ch) {
  std::vector<std::string> c = {"time"};
  for (const auto& x : ch) c.push_back(x.column);
  return c;
}

std::string ClassOfFolder(const std::string& folder) {
  std::string s = folder;
  for (char& c : s)
    c = c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A board's samples on a regular grid: the nominal rate is 1 / (median interval), to 1 mHz; row r
// must lie within a quarter period of grid point k0 + r (k0 = round(t_0 rate): a late start is
// padded with the first row, so sample k is at robot time k / rate as the format wants).
struct Grid {
  double rate_hz = 0;
  int64_t k0 = 0;
};
Grid CheckGrid(const NumericTable& t) {
  const std::vector<double>& time = t.col[0];
  if (time.size() < 2) throw ImportError(t.path + ":2: error: need at least two rows");
  std::vector<double> dt(time.size() - 1);
  for (size_t i = 1; i < time.size(); ++i) dt[i - 1] = time[i] - time[i - 1];
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  Grid g;
  g.rate_hz = std::round(1e3 / dt[dt.size() / 2]) / 1e3;
  g.k0 = std::llround(time[0] * g.rate_hz);
  if (g.k0 < 0)
    throw ImportError(t.path + ":" + std::to_string(t.line[0]) + ": error: negative time " +
                      core::FormatNumber(time[0]));
  for (size_t r = 0; r < time.size(); ++r) {
    const double off = time[r] - static_cast<double>(g.k0 + static_cast<int64_t>(r)) / g.rate_hz;
    if (std::fabs(off) > 0.25 / g.rate_hz)
      throw ImportError(t.path + ":" + std::to_string(t.line[r]) + ": error: time " +
                        core::FormatNumber(time[r]) + " is off the " +
                        core::FormatNumber(g.rate_hz) + " Hz sample grid by " +
                        core::Fixed(off, 4) + " s (a gap or jitter; rows must be regular)");
  }
  return g;
}

struct Board {
  NumericTable table;
  Grid grid;
};

// Writes one board's signals; appends their SensorInfo and returns the clipped count.
int64_t WriteBoard(tl::TrialLogWriter& w, const Board& b, const std::string& board,
                   const std::vector<Channel>& ch, const std::array<double, 3>& mount_pos,
                   const std::string& mount, std::vector<tl::SensorInfo>* sensors) {
  int64_t clipped_all = 0;
  for (size_t c = 0; c < ch.size(); ++c) {
    const std::vector<double>& v = b.table.col[c + 1];
    std::vector<float> s(static_cast<size_t>(b.grid.k0) + v.size());
    uint64_t clipped = 0;
    for (size_t k = 0; k < s.size(); ++k) {
      const size_t r = k < static_cast<size_t>(b.grid.k0) ? 0 : k - static_cast<size_t>(b.grid.k0);
      double x = v[r] / ch[c].range;
      if (std::fabs(x) >= 1) ++clipped, x = x > 0 ? 1 : -1;
      s[k] = static_cast<float>(x);
    }
    tl::SensorInfo si;
    si.name = ch[c].name;
    si.type = ch[c].type;
    si.medium = "solid";
    si.unit = ch[c].unit;
    si.range = ch[c].range;
    si.gain = 1;
    si.mount = mount;
    si.mount_pos_m = mount_pos;
    si.axis = ch[c].axis;
    si.bandwidth_hz = b.grid.rate_hz / 2;
    si.board = board;
    si.rate_hz = b.grid.rate_hz;
    si.file = "proprio/" + si.name + ".wav";
    si.samples = s.size();
    si.clipped = clipped;
    tl::WriteSignalWav(w.Path(si.file).string(), s, si.rate_hz);
    sensors->push_back(si);
    clipped_all += static_cast<int64_t>(clipped);
  }
  return clipped_all;
}

// Differential-drive odometry from the wheel speeds, one pose per wheel sample (robot time).
std::vector<tl::PoseSample> Odometry(const Board& wheels) {
  const auto& t = wheels.table.col[0];
  const auto& vl = wheels.table.col[3];
  const auto& vr = wheels.table.col[4];
  std::vector<tl::PoseSample> pose;
  double x = 0, y = 0, yaw = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const double v = (vl[k] + vr[k]) / 2;
    if (k > 0) {
      const double dt = t[k] - t[k - 1];
      const double vp = (vl[k - 1] + vr[k - 1]) / 2, wp = (vr[k - 1] - vl[k - 1]) / kTrackM;
      x += vp * std::cos(yaw + wp * dt / 2) * dt;
      y += vp * std::sin(yaw + wp * dt / 2) * dt;
      yaw += wp * dt;
    }
    pose.push_back({t[k], x, y, yaw, v});
  }
  return pose;
}

double EndOf(const Board& b) {
  return static_cast<double>(b.grid.k0 + static_cast<int64_t>(b.table.rows())) / b.grid.rate_hz;
}

// The run's row: its cut from the wheel speed (|velL| + |velR|) / 2, ending where every
// recording still runs (the IMU often stops a little before the wheels: ASPHALT 02 by 0.35 s).
BorealImportRow CutRun(const BorealRun& run, const Board& b_imu, const Board& b_wheels) {
  const auto& t = b_wheels.table.col[0];
  std::vector<double> speed(t.size());
  for (size_t k = 0; k < t.size(); ++k)
    speed[k] = (std::fabs(b_wheels.table.col[3][k]) + std::fabs(b_wheels.table.col[4][k])) / 2;
  BorealImportRow row;
  row.name = run.name();
  row.cls = run.cls;
  row.cut = CutConstantVelocity(t, speed, b_wheels.grid.rate_hz, run.pro_csv);
  row.imu_rows = static_cast<int>(b_imu.table.rows());
  row.pro_rows = static_cast<int>(b_wheels.table.rows());
  row.duration_s = std::max(EndOf(b_imu), EndOf(b_wheels));
  const double t_common = std::min(EndOf(b_imu), EndOf(b_wheels));
  row.cut.t_move_end = std::min(row.cut.t_move_end, t_common);
  row.cut.t_cv_end = std::min(row.cut.t_cv_end, t_common);
  if (!(row.cut.t_cv_end > row.cut.t_cv_start))
    throw ImportError(run.imu_csv + ": error: the recording ends at " +
                      core::FormatNumber(t_common) +
                      " s, before the constant-velocity part starts at " +
                      core::FormatNumber(row.cut.t_cv_start) + " s");
  return row;
}

BorealImportRow ImportRun(const BorealRun& run, const std::vector<std::string>& classes,
                          const fs::path& dest) {
  Board b_imu{ReadNumericCsv(run.imu_csv, Columns(ImuChannels())), {}};
  Board b_wheels{ReadNumericCsv(run.pro_csv, Columns(WheelChannels())), {}};
  b_imu.grid = CheckGrid(b_imu.table);
  b_wheels.grid = CheckGrid(b_wheels.table);
  BorealImportRow row = CutRun(run, b_imu, b_wheels);
  tl::TrialYaml y;
  tl::TrialLog& log = y.log;
  log.locale_id = row.name;
  log.locale_role = "real";
  log.wheel_track_m = kTrackM;
  log.wheel_radius_m = kWheelRadiusM;
  log.bumper_front_x_m = kBumperFrontM;
  log.speed_mps = row.cut.cruise_mps;
  log.duration_s = row.duration_s;
  log.end_reason = "end-of-log";
  log.t_rest_s = row.duration_s;
  log.moves.push_back(
      {0, 0, row.cut.t_move_start, row.cut.t_move_end, row.cut.t_cv_start, row.cut.t_cv_end});
  log.classes = classes;
  const auto cls = std::find(classes.begin(), classes.end(), run.cls) - classes.begin();
  log.labels.push_back({row.cut.t_cv_start, row.cut.t_cv_end, static_cast<tl::TerrainClass>(cls)});
  log.pose = Odometry(b_wheels);
  y.boards_synchronised = true;

  tl::TrialLogWriter w(dest, false);
  fs::create_directories(w.Path("proprio"));
  // The IMU's place on the Husky is not published: the base centre, 0.3 m up, is assumed.
  row.clipped += WriteBoard(w, b_imu, "imu", ImuChannels(), {-0.256, 0, 0.3}, "base", &y.sensors);
  row.clipped += WriteBoard(w, b_wheels, "wheels", WheelChannels(), {0, 0, kWheelRadiusM},
                            "drivetrain", &y.sensors);
  std::vector<tl::BoardInfo> boards(2);
  boards[0] = {"imu", b_imu.grid.rate_hz, {}, 0};
  boards[1] = {"wheels", b_wheels.grid.rate_hz, {}, 0};
  for (const auto& s : y.sensors)
    (s.board == "imu" ? boards[0] : boards[1]).signals.push_back(s.name);
  w.WriteClocks(boards, "imu", nullptr, true);
  w.WritePose(log.pose);
  w.WriteLabels(log.labels, classes);
  w.WriteTrialYaml(y);
  w.Commit();
  return row;
}

std::string RunsCsv(const BorealImportResult& r) {
  std::string o =
      "run,class,duration_s,t_move_start,t_move_end,t_cv_start,t_cv_end,cruise_mps,settled,"
      "imu_rows,pro_rows,clipped\n";
  for (const auto& x : r.runs)
    o += x.name + "," + x.cls + "," + core::Fixed(x.duration_s, 3) + "," +
         core::Fixed(x.cut.t_move_start, 3) + "," + core::Fixed(x.cut.t_move_end, 3) + "," +
         core::Fixed(x.cut.t_cv_start, 3) + "," + core::Fixed(x.cut.t_cv_end, 3) + "," +
         core::Fixed(x.cut.cruise_mps, 4) + "," + (x.cut.settled ? "1" : "0") + "," +
         std::to_string(x.imu_rows) + "," + std::to_string(x.pro_rows) + "," +
         std::to_string(x.clipped) + "\n";
  return o;
}

}  // namespace

std::vector<BorealRun> FindBorealRuns(const std::string& dir) {
  if (!fs::is_directory(dir)) throw ImportError(dir + ": error: not a folder");
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  std::vector<BorealRun> runs;
  for (const fs::path& f : folders) {
    std::map<std::string, std::array<std::string, 2>> pairs;  // NN -> imu, pro
    for (const auto& e : fs::directory_iterator(f)) {
      const std::string n = e.path().filename().string();
      if (n.size() < 9 || n.substr(n.size() - 4) != ".csv") continue;
      if (n.rfind("imu_", 0) == 0) pairs[n.substr(4, n.size() - 8)][0] = e.path().string();
      if (n.rfind("pro_", 0) == 0) pairs[n.substr(4, n.size() - 8)][1] = e.path().string();
    }
    for (const auto& [nn, p] : pairs) {
      if (p[0].empty() || p[1].empty())
        throw ImportError((p[0].empty() ? p[1] : p[0]) + ": error: no matching " +
                          (p[0].empty() ? "imu_" : "pro_") + nn + ".csv");
      runs.push_back({f.filename().string(), ClassOfFolder(f.filename().string()), nn, p[0], p[1]});
    }
  }
  if (runs.empty())
    throw ImportError(dir +
                      ": error: no runs (expected terrain folders of imu_NN.csv and "
                      "pro_NN.csv pairs)");
  return runs;
}

CvCut CutConstantVelocity(const std::vector<double>& t, const std::vector<double>& speed,
                          double rate_hz, const std::string& what) {
  CvCut c;
  std::vector<double> moving;
  int64_t first = -1, last = -1;
  for (size_t k = 0; k < speed.size(); ++k)
    if (speed[k] >= kMovingMps) {
      moving.push_back(speed[k]);
      if (first < 0) first = static_cast<int64_t>(k);
      last = static_cast<int64_t>(k);
    }
  if (moving.empty())
    throw ImportError(what + ": error: the robot never moves (no wheel speed >= " +
                      core::FormatNumber(kMovingMps) + " m/s)");
  std::sort(moving.begin(), moving.end());
  c.cruise_mps = moving[moving.size() / 2];
  c.t_move_start = t[static_cast<size_t>(first)];
  c.t_move_end = t[static_cast<size_t>(last)];
  const auto m = static_cast<int64_t>(std::ceil(kSettleS * rate_hz));
  const auto n = static_cast<int64_t>(speed.size());
  // Settled from k: the m samples from k all move and stay within 20 % (+ 0.02 m/s) of their
  // mean, whatever that speed is (runs drive at several speeds one after the other).
  auto settled_from = [&](int64_t k) {
    if (k + m > n) return false;
    double mean = 0;
    for (int64_t j = k; j < k + m; ++j) mean += speed[static_cast<size_t>(j)];
    mean /= static_cast<double>(m);
    for (int64_t j = k; j < k + m; ++j) {
      const double v = speed[static_cast<size_t>(j)];
      if (v < kMovingMps || std::fabs(v - mean) > 0.2 * mean + 0.02) return false;
    }
    return true;
  };
  int64_t k_start = -1, k_end = -1;
  for (int64_t k = first; k <= last && k_start < 0; ++k)
    if (settled_from(k)) k_start = k;
  for (int64_t k = last - m + 1; k >= first && k_end < 0; --k)
    if (settled_from(k)) k_end = k + m - 1;
  c.settled = k_start >= 0 && k_end > k_start;
  c.t_cv_start = c.settled ? t[static_cast<size_t>(k_start)] : c.t_move_start;
  c.t_cv_end = c.settled ? t[static_cast<size_t>(k_end)] : c.t_move_end;
  if (!(c.t_cv_end > c.t_cv_start))
    throw ImportError(what + ": error: the robot moves for less than one sample");
  return c;
}

BorealImportResult ImportBorealTc(const std::string& dir, const std::string& out,
                                  const BorealImportOptions& options,
                                  const std::function<void(int, int)>& progress) {
  const std::vector<BorealRun> runs = FindBorealRuns(dir);
  BorealImportResult r;
  for (const auto& run : runs)
    if (std::find(r.classes.begin(), r.classes.end(), run.cls) == r.classes.end())
      r.classes.push_back(run.cls);
  if (r.classes.size() > static_cast<size_t>(tl::kNumClasses))
    throw ImportError(dir + ": error: " + std::to_string(r.classes.size()) +
                      " terrain folders, a TrialLog's vocabulary holds at most " +
                      std::to_string(tl::kNumClasses));
  core::AtomicDir folder(out, options.replace);
  r.runs.resize(runs.size());
  std::atomic<int> done{0};
  const int total = static_cast<int>(runs.size());
  core::ParallelFor(total, options.threads, [&](int64_t task, int worker) {
    const auto i = static_cast<size_t>(task);
    r.runs[i] = ImportRun(runs[i], r.classes, folder.path() / runs[i].name());
    const int d = ++done;
    if (worker == 0 && progress) progress(d, total);
  });
  if (progress) progress(total, total);
  core::WriteFileAtomic(folder.path() / "runs.csv", RunsCsv(r));
  folder.Commit();
  return r;
}

}  // namespace lagr::importers
