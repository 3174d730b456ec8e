#pragma once
// The JSON reports of the motion commands (stretch --report, cycle --json, info --json, sync
// --beats --report), as
// plain structs: the field names are the report's keys.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tfwarp {

// Stages in order; "total" also holds the checks before the read.
struct MotionStretchTimingReport {
    double read = 0, curves = 0, analyse = 0, warp = 0, euler = 0, feet = 0, write = 0, total = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MotionStretchTimingReport, read, curves, analyse, warp, euler, feet, write,
                                   total)

struct MotionStretchReport {
    std::string input, output;
    std::size_t input_frames = 0, output_frames = 0;
    double rate = 0;
    std::string method, root;
    bool cycle_found = false;
    double cycle_frames = 0;
    std::size_t window_frames = 0, input_windows = 0, output_windows = 0, jumps = 0;
    std::vector<std::size_t> window_bounds;
    std::vector<double> window_cost;
    unsigned threads = 0;
    double input_turn_degrees = 0, output_turn_degrees = 0, planned_turn_degrees = 0;
    bool turn_kept = false;
    double turn_scale = 0, planted_root_shift = 0;
    std::string feet;
    std::size_t foot_contacts = 0, foot_contacts_held = 0, foot_frames_changed = 0;
    MotionStretchTimingReport timing_ms;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MotionStretchReport, input, output, input_frames, output_frames, rate,
                                   method, root, cycle_found, cycle_frames, window_frames, input_windows,
                                   output_windows, jumps, window_bounds, window_cost, threads,
                                   input_turn_degrees, output_turn_degrees, planned_turn_degrees, turn_kept,
                                   turn_scale, planted_root_shift, feet, foot_contacts, foot_contacts_held,
                                   foot_frames_changed, timing_ms)

struct GroupCycleReport {
    std::string name;
    std::size_t curves = 0;
    bool found = false;
    double cycle_frames = 0, cycle_seconds = 0, confidence = 0;
    std::string from_gait;  // "", "gait" or "half gait" (warp::GroupCycleSummary)
    double own_frames = 0;  // the group's own strongest lag when from_gait is set
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(GroupCycleReport, name, curves, found, cycle_frames, cycle_seconds,
                                   confidence, from_gait, own_frames)

struct MotionCycleReport {
    std::string input;
    double rate = 0;
    std::size_t frames = 0;
    std::string groups_from;
    bool found = false;
    double cycle_frames = 0, cycle_seconds = 0;  // 0 when none was found
    std::string driving_group;
    std::string driving_reason;  // why that group set the window
    std::vector<GroupCycleReport> groups;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MotionCycleReport, input, rate, frames, groups_from, found, cycle_frames,
                                   cycle_seconds, driving_group, driving_reason, groups)

// "joints" is left out of a CSV's report (motion_info_json).
struct MotionInfoReport {
    std::string input, kind = "motion", format;
    std::size_t frames = 0;
    double rate = 0, duration_seconds = 0;
    std::size_t channels = 0, joints = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MotionInfoReport, input, kind, format, frames, rate, duration_seconds,
                                   channels, joints)

// sync --beats; "not_placed_because" is left out when the footfalls were placed.
struct FootfallOffsetsReport {
    nlohmann::json input_as_is, duration_fit_only, output;  // milliseconds; null: no footfall counted
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FootfallOffsetsReport, input_as_is, duration_fit_only, output)

struct SyncBeatsReport {
    std::string input, output, reference, method;
    double input_seconds = 0, reference_seconds = 0;
    std::size_t output_frames = 0;
    double output_seconds = 0, duration_error_frames = 0;
    double bpm = 0, beat_period_seconds = 0, tempo_strength = 0;
    std::vector<double> beats, footfalls_in, footfalls_out;
    bool placed = false, whole_cycles = false;
    long long cycle_frames_added = 0;
    std::vector<double> footfalls_after_cycles;
    std::string not_placed_because;
    int steps_per_anchor = 1, beats_per_anchor = 1;
    double step_seconds = 0, pace = 1;
    std::string pairing;                       // the steps per beat chosen, and why
    std::vector<std::vector<double>> anchors;  // [footfall s, beat s]
    FootfallOffsetsReport mean_offset_ms;
    std::vector<std::string> warnings;
    double timing_ms = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SyncBeatsReport, input, output, reference, method, input_seconds,
                                   reference_seconds, output_frames, output_seconds, duration_error_frames,
                                   bpm, beat_period_seconds, tempo_strength, beats, footfalls_in,
                                   footfalls_out, placed, whole_cycles, cycle_frames_added,
                                   footfalls_after_cycles, not_placed_because, steps_per_anchor,
                                   beats_per_anchor, step_seconds, pace, pairing, anchors, mean_offset_ms,
                                   warnings, timing_ms)

}  // namespace tfwarp
