// tfwarp loop IN OUT: a clip of whole cycles whose last frame flows into its first.
#include <memory>

#include "commands.hpp"
#include "motion_commands.hpp"
#include "worker_threads.hpp"

namespace tfwarp {

RunCommand add_loop_command(CLI::App& app) {
    auto req = std::make_shared<LoopRequest>();
    auto* cmd = app.add_subcommand("loop", "Make a seamless loop of whole cycles of a motion (BVH or CSV)");
    cmd->add_option("IN", req->input, "input motion (.bvh, .csv)")->required();
    cmd->add_option("OUT", req->output, "output motion, same format")->required();
    cmd->add_option("--cycles", req->cycles, "whole cycles in the loop (default 2)")
        ->type_name("K")
        ->check(CLI::Range(1LL, 1000LL));
    cmd->add_option("--root", req->root, "root travel per cycle kept (travel) or removed (inplace)")
        ->check(CLI::IsMember({"travel", "inplace"}));
    cmd->add_option("--feet", req->feet,
                    "planted feet kept planted (lock, default: a contact sliding over twice the input's is "
                    "held by leg IK) or left as warped (free)")
        ->check(CLI::IsMember({"lock", "free"}));
    cmd->add_option("--window", req->window, "cycle length in frames (default: detected)")->type_name("N");
    cmd->add_option("--groups", req->groups, "joint groups {\"name\": [joints]}")->type_name("FILE.json");
    add_threads_option(cmd, req->threads);
    return [req]() { return run_loop_motion(*req); };
}

}  // namespace tfwarp
