"""The first-run compilation of the numba kernels, announced on the terminal with its time.

The kernels (eurocheck/solver/_modal_kernels.py, eurocheck/ttbi/_kernel3d.py, _track_kernel3d.py
and the helpers they call, `kernel_cache.KERNEL_SOURCES`) are compiled by numba on their first call and cached on disk (`cache=True`: in the __pycache__
folder next to the kernel file, or in NUMBA_CACHE_DIR when it is set); later runs load them from
the cache. numba raises its "numba:compile" event only after it has looked in the cache and found
nothing, just before it compiles: `announced_compilation` listens to that event, says once that
compilation starts and, at the end, how long it took.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

ANNOUNCEMENT = "compiling solver kernels, first run only (numba caches them on disk) ..."


@dataclass(frozen=True)
class Compilation:
    """One kernel compiled for one signature."""

    kernel: str  # module-qualified name of the kernel
    signature: str  # numba's argument types
    seconds: float  # wall time, including the kernels it calls that compiled with it [s]
    depth: int  # 0: compiled for a call from Python; above 0: compiled as a callee of another kernel
    cpu_seconds: float = 0.0  # CPU time of this process meanwhile, the fair measure on a shared machine [s]


@dataclass
class CompileWatch:
    """Records every compilation (a cache miss) while it is installed; `say` is told once, at the first."""

    say: Callable[[str], None]
    compilations: list[Compilation] = field(default_factory=list)
    seconds: float = 0.0  # wall time of the outermost compilations [s]
    cpu_seconds: float = 0.0  # CPU time of this process during the outermost compilations [s]
    _open: list[tuple[float, float]] = field(default_factory=list)  # (wall, CPU) start times of the compilations in progress

    def on_start(self, event) -> None:
        if not self._open and not self.compilations:
            self.say(ANNOUNCEMENT)
        self._open.append((time.perf_counter(), time.process_time()))

    def on_end(self, event) -> None:
        wall, cpu = self._open.pop()
        elapsed, cpu = time.perf_counter() - wall, time.process_time() - cpu
        dispatcher = event.data["dispatcher"]
        name = f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__qualname__}"
        self.compilations.append(Compilation(name, ", ".join(str(a) for a in event.data["args"]), elapsed, len(self._open), cpu))
        if not self._open:
            self.seconds += elapsed
            self.cpu_seconds += cpu


@contextlib.contextmanager
def announced_compilation(say: Callable[[str], None]) -> Iterator[CompileWatch]:
    """Within the block, say ANNOUNCEMENT before the first kernel compiles; after the block, if any
    kernel compiled, say how long the compilation took. Nothing is said when every kernel came from
    the cache. An exception (Ctrl-C included) leaves the block without the closing line."""
    from numba.core import event  # numba is imported by the analysis anyway

    class Listener(event.Listener):  # numba accepts only its own Listener subclasses
        on_start = staticmethod(lambda e: watch.on_start(e))
        on_end = staticmethod(lambda e: watch.on_end(e))

    watch = CompileWatch(say)
    with event.install_listener("numba:compile", Listener()):
        yield watch
    if watch.compilations:
        kernels = sum(c.depth == 0 for c in watch.compilations)
        say(f"solver kernels compiled in {watch.seconds:.1f} s ({kernels} kernel call signatures); later runs load them from the cache")
