// Fault injection for the output writer's tests (internal header). With
// INCAL_FAULT_INJECT=OP:N:ACTION in the environment, the N-th call (1-based)
// of OP in this process fails (ACTION fail: as if with EIO), kills the
// process (ACTION kill: SIGKILL, as a power cut would) or raises SIGINT and
// goes ahead (ACTION sigint: a Ctrl-C at a known point). OP is one of
// open, write, fsync, rename, mkdir. Unset, it costs one branch.
#ifndef INCAL_CORE_SRC_FAULT_INJECTION_H_
#define INCAL_CORE_SRC_FAULT_INJECTION_H_

namespace incal {
namespace internal {

// True when this call of `op` must fail (errno is then set to EIO).
bool InjectFault(const char* op);

}  // namespace internal
}  // namespace incal

#endif  // INCAL_CORE_SRC_FAULT_INJECTION_H_
