"""The order of one communication step, from the connections and the FMUs' declared direct
feedthrough.

An output that depends directly on an input (ModelStructure) can be read only after that
input was set this step, and the input only after the output feeding it was read. Over the
outputs of all components this is a graph; a topological order of it gives the step:

    for each output, in order: set the inputs it depends on (from outputs already read),
                               read it
    set every other connected input;  doStep every component from t_k over h

so that each FMU sees at t_k the values of t_k, as robocosim's own loop does. An output with
no declared dependencies depends on every input (FMI's reading). A cycle is an algebraic
loop that no order resolves: an :class:`~robocosim.errors.SspError` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass

from cosim.ssp.check import BoundSystem
from robocosim.errors import SspError

__all__ = ["Action", "schedule", "recorded_outputs"]


@dataclass(frozen=True)
class Action:
    """``kind`` "get" (read these outputs) or "set" (set these inputs) of ``component``."""

    kind: str
    component: str
    names: tuple[str, ...]


def recorded_outputs(bound: BoundSystem) -> list[tuple[str, str]]:
    """Every output connector of the system, (component, connector), in SSD order."""
    return [(c.component.name, conn.name) for c in bound.components.values()
            for conn in c.component.connectors if conn.kind == "output"]


def _feeds(bound: BoundSystem) -> dict[tuple[str, str], tuple[str, str]]:
    """input (component, connector) -> the output that feeds it."""
    return {link.connection.end: link.connection.start for link in bound.links}


def direct_inputs(bound: BoundSystem, component: str, output: str,
                  connected: set[tuple[str, str]]) -> list[str]:
    """The connected inputs of ``component`` that ``output`` depends on directly."""
    b = bound.components[component]
    declared = b.info.dependencies.get(output)
    inputs = [n for n, v in b.info.variables.items() if v.causality == "input"]
    names = inputs if declared is None else [n for n in declared if n in inputs]
    return [n for n in names if (component, n) in connected]


def _graph(bound: BoundSystem, outputs: list[tuple[str, str]]):
    feeds = _feeds(bound)
    connected = set(feeds)
    needs = {o: direct_inputs(bound, o[0], o[1], connected) for o in outputs}
    edges: dict[tuple[str, str], list[tuple[str, str]]] = {o: [] for o in outputs}
    for o in outputs:
        for name in needs[o]:
            edges.setdefault(feeds[(o[0], name)], []).append(o)
    return needs, edges, feeds


def _cycle(edges, remaining) -> list[tuple[str, str]]:
    """One cycle among the ``remaining`` outputs (each has an unmet predecessor)."""
    preds = {o: [p for p in remaining if o in edges.get(p, ())] for o in remaining}
    path, node = [], next(iter(remaining))
    while node not in path:
        path.append(node)
        node = preds[node][0]
    loop = path[path.index(node):][::-1]     # each feeds the next
    return loop + [loop[0]]


def _loop_error(cycle, needs, feeds) -> SspError:
    steps = []
    for src, dst in zip(cycle, cycle[1:]):
        via = next(n for n in needs[dst] if feeds[(dst[0], n)] == src)
        steps.append(f"{'.'.join(src)} -> {dst[0]}.{via}, which {'.'.join(dst)} depends on")
    return SspError(f"algebraic loop of direct feedthrough: {'; '.join(steps)}; every output "
                    "in it depends directly on an input fed from the loop (an output without "
                    "declared dependencies depends on every input), so no order of the step "
                    "exists: break the loop with an FMU whose output does not feed through")


def _topological(outputs, edges, needs, feeds) -> list[tuple[str, str]]:
    indegree = {o: 0 for o in outputs}
    for src, dsts in edges.items():
        for d in dsts:
            indegree[d] += 1 if src in indegree else 0
    ready = [o for o in outputs if indegree[o] == 0]
    order: list[tuple[str, str]] = []
    while ready:
        last = order[-1][0] if order else None
        pick = next((o for o in ready if o[0] == last), ready[0])
        ready.remove(pick)
        order.append(pick)
        for d in edges.get(pick, ()):
            indegree[d] -= 1
            if indegree[d] == 0:
                ready.append(d)
        ready.sort(key=outputs.index)
    if len(order) < len(outputs):
        remaining = [o for o in outputs if o not in order]
        raise _loop_error(_cycle(edges, remaining), needs, feeds)
    return order


def _append(actions: list[Action], kind: str, component: str, names) -> None:
    if actions and actions[-1].kind == kind and actions[-1].component == component:
        actions[-1] = Action(kind, component, actions[-1].names + tuple(names))
    else:
        actions.append(Action(kind, component, tuple(names)))


def schedule(bound: BoundSystem) -> list[Action]:
    """The gets and sets of one step, in order (the doSteps follow them).

    Raises
    ------
    SspError
        An algebraic loop of direct feedthrough (the message names its connections).
    """
    outputs = list(dict.fromkeys(recorded_outputs(bound)
                                 + [link.connection.start for link in bound.links]))
    needs, edges, feeds = _graph(bound, outputs)
    actions: list[Action] = []
    done: set[tuple[str, str]] = set()
    read: set[tuple[str, str]] = set()
    for component, output in _topological(outputs, edges, needs, feeds):
        missing = [n for n in needs[(component, output)] if (component, n) not in done]
        if missing:
            # with the inputs it needs, set those whose source was read too: fewer calls
            ready = [e[1] for e in feeds if e[0] == component and e not in done
                     and feeds[e] in read and e[1] not in missing]
            _append(actions, "set", component, missing + ready)
            done.update((component, n) for n in missing + ready)
        _append(actions, "get", component, [output])
        read.add((component, output))
    rank = {name: i for i, name in enumerate(bound.components)}
    for end in sorted((e for e in feeds if e not in done), key=lambda e: rank[e[0]]):
        _append(actions, "set", end[0], [end[1]])
    return actions
