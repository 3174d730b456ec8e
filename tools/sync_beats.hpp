#pragma once
// `tfwarp sync MOTION OUT --to MUSIC --beats`: the motion's footfalls placed on the
// soundtrack's beats where the tempo allows, and its duration fitted to the soundtrack's.
#include "sync_commands.hpp"

namespace tfwarp {

// Called by `sync` after its argument checks. Returns the exit status.
int run_sync_beats(const SyncRequest& request);

}  // namespace tfwarp
