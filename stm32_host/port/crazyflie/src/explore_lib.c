// The exploration library and the parts of the shared core it uses, compiled into the app by the
// firmware's Kbuild as one translation unit (Kbuild only builds objects below the app folder).
// The CMake build links the same sources as libexplore.a / libscout_common.a instead.
#include "../../../src/explore.c"
#include "../../../src/explore_config.c"
#include "../../../src/explore_frontier.c"
#include "../../../src/explore_guard.c"
#include "../../../src/explore_random.c"
#include "../../../src/explore_rotate.c"
#include "../../../src/explore_spiral.c"
#include "../../../src/explore_tof.c"
#include "../../../src/explore_turn.c"
#include "../../../src/explore_wall.c"
#include "../../../src/explore_supervisor.c"
#include "../../../src/target_map.c"
#include "../../../src/target_link.c"
#include "../../../../common/src/angle.c"
#include "../../../../common/src/link.c"
#include "../../../../common/src/rng.c"
