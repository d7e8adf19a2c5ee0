#pragma once
//! Logs of any serial chain for identification (issue 14, item 4): a CSV with a header row,
//! read through a column mapping and units into SI, split at gaps, put on a uniform time
//! grid, and differentiated.
//!
//! - **Columns**: keys t, q1..qn, qd1..qdn (optional, all or none), tau1..taun; each maps to
//!   a header name of the file, by default the key itself (`--columns t=time,q1=pos_0,…`, or
//!   a YAML file of the same map).
//! - **Units** (`--units t=ms,q=deg,…`): t in s or ms; revolute positions q in rad or deg
//!   and their velocities qd in rad/s or deg/s (by default q's unit per second: q=deg reads
//!   deg/s; `q=deg,qd=rad/s` another); prismatic positions and velocities d in m or mm (mm/s);
//!   a velocity column whose magnitude is not that of its position's rate of change (off by
//!   more than 2× either way on a joint that moves) is an Error that names both columns and
//!   the ratio (57.3: deg/s read as rad/s); torques tau in Nm (N for a prismatic joint) or A,
//!   motor currents, which
//!   become joint torques k_t,i · k_r,i · i with the torque constants of the problem
//!   (identification.torque_constants) and the gear ratios of the robot.
//! - **Gaps**: a step longer than kGapFactor times the median step starts a new segment;
//!   segments are filtered and differentiated separately and never across a gap.
//! - **Irregular sampling**: inside a segment, times more than 1e-6 of the step off the
//!   uniform grid t₀ + k h are resampled on it by linear interpolation (position error
//!   ≤ h² max|q̈| / 8, 1.3e-6 rad at h = 1 ms and q̈ = 10 rad/s²).
//! - **Derivatives**: q through a zero-phase low-pass then central differences, or a
//!   Savitzky–Golay filter (degree 4, window from the cutoff); the measured torque is never
//!   filtered. Ends where the filter has no support are dropped.
//!
//! Errors name the file, the row (1-based, the header is row 1), the column and the value.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/identification/derivative_method.hpp"

namespace robotune {

//! A step longer than this many median steps is a gap.
inline constexpr double kGapFactor = 2.5;

//! Where a log's quantities are and in which units.
struct JointLogFormat {
  std::map<std::string, std::string> columns;  //!< key (t, q1, qd1, tau1, …) → header name; unset keys: the key
  double time_scale = 1.0;       //!< s per unit of t (ms: 1e-3, us: 1e-6, ns: 1e-9)
  double angle_scale = 1.0;      //!< rad per unit of revolute q (deg: π/180)
  //! rad/s per unit of revolute qd (deg/s: π/180); negative: angle_scale (q's unit per second).
  double angular_velocity_scale = -1.0;
  double length_scale = 1.0;     //!< m per unit of prismatic q and qd (mm: 1e-3)
  bool currents = false;         //!< tau columns are motor currents [A]
  std::vector<double> torque_constants;  //!< k_t per joint [N m/A or N/A at the motor], with currents
  std::vector<double> gear_ratios;       //!< k_r per joint, with currents
  //! The robot's joint limits, per joint (empty: not checked; infinite or lower = upper:
  //! none). A position beyond [lower, upper] by more than kLimitSlack of the range (at least
  //! kLimitSlackAngle rad or kLimitSlackLinear m), or a torque above kEffortSlack times the
  //! effort limit, is an error naming the row and column, with the unit hint (degrees read as
  //! radians, mm as m, another torque unit).
  std::vector<double> lower, upper, effort;
};
inline constexpr double kLimitSlack = 0.25, kLimitSlackAngle = 1.0, kLimitSlackLinear = 0.1, kEffortSlack = 10.0;

//! `--columns`: "key=column,…" (keys t, q1..qn, qd1..qdn, tau1..taun for n joints), or the
//! path of a YAML file (ending .yaml or .yml) holding that map. Unknown keys, a key given
//! twice or two keys on one column are errors naming the option.
std::map<std::string, std::string> parse_log_columns(const std::string& text, int joints);
//! `--units`: "t=s|ms|us|ns,q=rad|deg,qd=rad/s|deg/s,d=m|mm,tau=Nm|A" into `format` (what is
//! not given stays SI; qd not given follows q: q=deg reads deg/s). Times as large as
//! nanoseconds since 1970 are read as doubles: about 0.3 µs apart, well inside a 1 kHz step.
void parse_log_units(const std::string& text, JointLogFormat& format);

//! The rates a robot's joint log is plausibly sampled at [Hz]: outside them, the unit of the
//! time column is the likelier mistake. A log sampled faster than kMostPlausibleRate (by more
//! than 1 %) is an error.
inline constexpr double kLeastPlausibleRate = 10.0, kMostPlausibleRate = 100e3;

//! For a log whose time column seems to be in another unit than the one given (`given`, s per
//! unit) and whose median step is `raw_step` in the file's own units: "if the time column is
//! in milliseconds (a log at 1000 Hz), give --units t=ms" for each unit of t (s, ms, us, ns)
//! other than `given` that samples the log at a rate in [lowest_rate, highest_rate], joined
//! by "; or, "; "" when none does.
std::string time_unit_hint(double raw_step, double given, double lowest_rate = kLeastPlausibleRate,
                           double highest_rate = kMostPlausibleRate);

//! A log read into SI units, in file order.
struct JointLog {
  std::string source;               //!< the file
  std::vector<double> t;            //!< [s], increasing
  Eigen::MatrixXd q, qd, tau;       //!< samples × joints (qd empty when the log has none)
  std::vector<std::size_t> rows;    //!< each sample's row in the file
  double time_scale = 1.0;          //!< s per unit of the file's time column (--units t)
  std::size_t size() const { return t.size(); }
  bool has_velocity() const { return qd.size() > 0; }
};

//! Reads `path` for a chain of `prismatic.size()` joints (prismatic[i]: joint i is
//! prismatic). Bad input — an unreadable or empty file, a missing or repeated column, a
//! cell that is not a finite number, time that does not increase, fewer than 2 rows — is an
//! Error naming the file, row, column and value.
JointLog load_joint_log(const std::string& path, const std::vector<bool>& prismatic, const JointLogFormat& format);

//! A stretch of the log on a uniform grid.
struct JointLogSegment {
  double t0 = 0.0, step = 0.0;
  Eigen::MatrixXd q, qd, tau;  //!< samples × joints (qd empty when the log has none)
  //! The log's own samples in the segment, their times [s] and torques (samples × joints):
  //! the grid serves the filter only, and `differentiate` returns q, q̇, q̈ interpolated back
  //! to these times with τ as measured there, so that no torque is interpolated (across a
  //! Coulomb jump, a missing or jittered row's would be off by up to half the jump, and
  //! averaging two rows' noise would lower the RMS below σ). Empty: the grid samples.
  std::vector<double> sample_t;
  Eigen::MatrixXd sample_tau;
  std::size_t first_row = 0;   //!< the file row where it starts
  std::size_t size() const { return static_cast<std::size_t>(q.rows()); }
};

//! What `uniform_segments` did.
struct JointLogLayout {
  double step = 0.0;           //!< the median step [s]
  int gaps = 0;                //!< steps longer than kGapFactor · step
  double longest_gap = 0.0;    //!< [s]
  bool resampled = false;      //!< some segment was not on its uniform grid
  double max_jitter = 0.0;     //!< largest |t − grid| / step before resampling
};

//! The samples of `log` in [t_begin, t_end) split at gaps and put on the uniform grid of
//! the whole log's median step (linear interpolation where the times are off it; the log's
//! own samples are kept beside, JointLogSegment::sample_t). Gaps no
//! longer than `bridge` [s] are not split but interpolated across (for the spectrum that
//! chooses a cutoff: a few missing samples do not change a motion's bandwidth).
std::vector<JointLogSegment> uniform_segments(const JointLog& log, double t_begin, double t_end,
                                              JointLogLayout* layout = nullptr, double bridge = 0.0);

//! Where the last `share` of the log's recorded time begins [s]: the time before which
//! (1 − share) of it lies, pauses (steps longer than kSpectrumBridge, 50 ms, and than
//! kGapFactor median steps) not counted, so that a pause between two recordings does not
//! decide the split. Without pauses (a few missing samples at most): t_0 + (1 − share)(t_end
//! − t_0). The log must not be empty.
double recorded_time_split(const JointLog& log, double share);

//! The longest gap the spectrum of a log bridges when it chooses the cutoff [s].
inline constexpr double kSpectrumBridge = 0.05;

//! A differentiated segment: q (smoothed), q̇, q̈ and the measured τ, end samples dropped.
struct DifferentiatedSegment {
  std::vector<double> t;
  Eigen::MatrixXd q, qd, qdd, tau;
  std::size_t size() const { return t.size(); }
};

//! Samples `differentiate` drops at each end of a segment of step h.
std::size_t derivative_trim(DerivativeMethod method, double step, double cutoff);
//! The Savitzky–Golay half window m (window 2m + 1, degree 4) whose −3 dB frequency is
//! about `cutoff` (Schafer, "What is a Savitzky–Golay filter?", IEEE SPM 2011:
//! f_c ≈ (d + 1) / (3.2 m − 4.6) · f_s / 2), at least 3.
int savitzky_golay_half_window(double step, double cutoff);

//! q̇, q̈ (and a smoothed q) of a uniform segment. With the filter: q through
//! zero_phase_lowpass at `cutoff`, central differences (q̇ from the logged velocity when the
//! log has it, filtered the same way, q̈ its central difference); with Savitzky–Golay: the
//! degree-4 least-squares polynomial over the window, its value and first two derivatives
//! (from q̇ and its first derivative when logged). When the segment keeps the log's own
//! samples (uniform_segments), the result is at their times inside the trimmed range: q, q̇
//! and q̈ interpolated linearly between grid points (exact on the grid), τ as measured;
//! otherwise at the grid times with the grid's τ. A segment no longer than twice the trim
//! gives no sample.
DifferentiatedSegment differentiate(const JointLogSegment& segment, DerivativeMethod method, double cutoff);

//! The cutoff [Hz] of a motion whose highest frequency is `bandwidth` [Hz]: 10 times it,
//! within [1 Hz, 0.2 / step] (the rule of cutoff_from_spectrum, and of generated data whose
//! identification.filter_cutoff is not given: their excitation's highest harmonic).
double cutoff_for_bandwidth(double bandwidth, double step);

//! A low-pass cutoff [Hz] for a log whose setting is not given: cutoff_for_bandwidth of the
//! frequency below which 99.9 % of the power of the detrended joint positions lies (summed
//! over the joints, on the longest segment with gaps up to kSpectrumBridge bridged: a 5 ms
//! gap in a 16 s log moved the cutoff from 7.5 to 10 Hz when the spectrum was that of
//! the longer part alone).
double cutoff_from_spectrum(const JointLogSegment& segment);

}  // namespace robotune
