#pragma once
// What libtfwarp.so exports: the tfwarp namespace and nothing of the engine behind it.
#define TFWARP_API __attribute__((visibility("default")))
