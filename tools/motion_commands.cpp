// Placeholder until the motion front end lands: replace this file's bodies.
#include "motion_commands.hpp"

#include "av/error.hpp"

namespace tfwarp {

int run_stretch_motion(const StretchRequest& request) {
    throw av::Error(request.input + ": motion files are not supported yet");
}

int run_cycle_motion(const CycleRequest& request) {
    throw av::Error(request.input + ": motion files are not supported yet");
}

int run_info_motion(const InfoRequest& request) {
    throw av::Error(request.input + ": motion files are not supported yet");
}

}  // namespace tfwarp
