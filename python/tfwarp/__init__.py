"""tfwarp: time-warping of audio and motion by whole cycles (the engine of the tfwarp command).

Audio is a numpy array of frames (mono) or frames x channels; results are float32. Keyword
names follow the command's options. Bad input raises ValueError (OSError for files) with the
command's message.
"""
from ._tfwarp import (  # noqa: F401
    Motion,
    StreamStretcher,
    TimeMap,
    __version__,
    align,
    cycle,
    loop_motion,
    motion_cycle,
    read_bvh,
    read_motion,
    stretch,
    stretch_motion,
    write_bvh,
    write_motion,
)
