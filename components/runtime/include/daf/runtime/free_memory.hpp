#pragma once
// Gives the memory a process has freed back to the kernel. glibc's malloc
// keeps it: a large block freed raises the threshold above which blocks are
// mapped on their own, later large blocks then come from the heap, and the
// heap's free pages stay resident unless they lie at its top. A process
// that works once an episode on buffers whose sizes vary (a sound, its
// room's impulse responses, the models' tensors) so grows in steps to the
// high-water mark of the sizes it has met: the soak measured +2 to +3 % over
// 2000 episodes for the sound processes and the simulator, and malloc_trim
// called in the running modular predictor (gdb) gave back 9.8 MB of its
// 251 MB, leaving it below its size after 100 episodes (docs/reliability.md,
// "Soak"). Called once an episode, off the step's path.
namespace daf::runtime {

void release_free_memory();

}  // namespace daf::runtime
