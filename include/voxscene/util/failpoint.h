// Named points between the stages of a job where a test can stop the process as a kill
// would: with VOXSCENE_FAILPOINT=<name> in the environment, failpoint("<name>") ends the
// process by SIGKILL (no cleanup, no flush). The kill tests of resume use them to stop
// between every two stages; without the variable a failpoint does nothing.
#pragma once

namespace voxscene {

void failpoint(const char* name);

}  // namespace voxscene
