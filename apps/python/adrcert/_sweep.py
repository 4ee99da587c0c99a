"""adrcert.sweep: many scenarios through one command, serially or on a dask.distributed
cluster (docs/python.md "Sweeps over many scenarios")."""
from __future__ import annotations

from typing import Any, Iterable, Optional

from . import _core

_SWEEP_COMMANDS = ("certify", "bandwidth", "simulate", "crosscheck", "region", "tune")


def _sweep_chunk(command: str, scenarios: list[_core.Scenario],
                 options: dict[str, Any]) -> list[_core.Result]:
    """One task of a sweep: `command` on each scenario of the chunk, in order."""
    fn = getattr(_core, command)
    return [fn(s, **options) for s in scenarios]


def _sweep_progress(progress: Optional[bool], total: int, command: str) -> Any:
    if progress is False or total == 0:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            raise ImportError("sweep(progress=True) needs tqdm (Debian: python3-tqdm)") from None
        return None
    # progress=None: the bar appears only once the sweep has run for two seconds.
    return tqdm(total=total, desc="adrcert " + command, unit="scenario",
                delay=0.0 if progress else 2.0)


def sweep(scenarios: Iterable[_core.Scenario], command: str = "bandwidth", client: Any = None,
          chunk_size: Optional[int] = None, progress: Optional[bool] = None,
          **options: Any) -> list[_core.Result]:
    """Runs `command` ("certify", "bandwidth", "simulate", "crosscheck", "region", "tune") on
    every scenario and returns the list of result dicts in input order, each what the command
    itself returns; `options` are passed to it (e.g. kappa=0.1 for bandwidth).

    Without `client` the sweep runs here, one scenario after another. With a
    dask.distributed Client (LocalCluster, or Client("scheduler:8786") for a real cluster)
    the scenarios go out in chunks of `chunk_size` (default: about four chunks per worker
    thread, so each task does real work; chunk k takes every m-th scenario from k, which
    spreads a grid's expensive corner over the tasks) and the results come back in input
    order, identical to the serial ones. Scenarios given as paths must be readable where the workers run;
    dicts travel with the task.

    Every scenario is validated here before any work starts: a bad one raises ValueError
    "scenarios[i]: <the command's message>". progress=None shows a tqdm bar once the sweep
    has run for 2 s, True at once, False never.
    """
    if command not in _SWEEP_COMMANDS:
        raise ValueError("command = %s: expected one of %s" % (command, ", ".join(_SWEEP_COMMANDS)))
    if isinstance(scenarios, (str, dict)) or not hasattr(scenarios, "__iter__"):
        raise ValueError("scenarios: expected a list of scenarios (dicts or paths)")
    scenarios = list(scenarios)
    for i, s in enumerate(scenarios):
        try:
            _core.scenario(s)
        except ValueError as e:
            raise ValueError("scenarios[%d]: %s" % (i, e)) from None
    if chunk_size is None:
        threads = 1
        if client is not None:
            workers = client.scheduler_info().get("workers", {})
            threads = max(1, sum(int(w.get("nthreads", 1)) for w in workers.values()))
        chunk_size = max(1, -(-len(scenarios) // (4 * threads)))
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError("chunk_size = %r: expected an integer >= 1" % (chunk_size,))

    bar = _sweep_progress(progress, len(scenarios), command)
    try:
        if client is None:
            results: list[_core.Result] = []
            for s in scenarios:
                results.extend(_sweep_chunk(command, [s], options))
                if bar is not None:
                    bar.update(1)
            return results
        from distributed import as_completed

        # Interleaved chunks (chunk k holds scenarios k, k + m, k + 2m, ...): in a grid the
        # cost follows the position, so this spreads the expensive ones over the tasks.
        m = -(-len(scenarios) // chunk_size)
        index = [list(range(k, len(scenarios), m)) for k in range(m)]
        futures = [client.submit(_sweep_chunk, command, [scenarios[i] for i in idx], options,
                                 pure=False) for idx in index]
        size = {f.key: len(idx) for f, idx in zip(futures, index)}
        for f in as_completed(futures):
            if bar is not None:
                bar.update(size[f.key])
        gathered: list[Any] = [None] * len(scenarios)
        for idx, chunk in zip(index, client.gather(futures)):
            for i, r in zip(idx, chunk):
                gathered[i] = r
        return gathered
    finally:
        if bar is not None:
            bar.close()
