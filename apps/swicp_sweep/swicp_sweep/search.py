"""Compass search over class weights: the coordinate moves of one round are evaluated together.

Coordinate descent moves one weight at a time; here every single-weight move of a round (each weight
multiplied and divided by the step factor) is one batch, so a cluster evaluates them in parallel, and
the best move is taken. When no move improves by more than `tolerance` the step shrinks (factor ->
sqrt(factor)) until it is below `min_step`. Weights move on a log scale (0.5 and 2 are equally far
from 1) within [low, high]. Deterministic: the same objective gives the same path, so a resumed search
replays the finished rounds from the sweep's results instead of running them again.
"""
import math


def neighbours(weights, step, low, high):
    """Every single-weight move of `weights` by the factor `step`, clipped; no duplicates, none equal to it."""
    moves = []
    for name in weights:
        for factor in (step, 1.0 / step):
            value = min(high, max(low, (weights[name] if weights[name] > 0 else low) * factor))
            value = float(f"{value:.4g}")  # a short INI value, and the same key for the same move
            if not math.isclose(value, weights[name]):
                candidate = dict(weights, **{name: value})
                if candidate not in moves:
                    moves.append(candidate)
    return moves


def compass_search(start, evaluate, step=2.0, min_step=1.2, low=0.02, high=4.0, tolerance=0.001, max_rounds=10,
                   report=None):
    """Minimises `evaluate(list of weight dicts) -> list of objectives`, called once per round.

    Returns (best weights, its objective, trace); trace rows are dicts with round, step, weights,
    objective and accepted. `report(text)` gets one line per round.
    """
    current = dict(start)
    (current_value,) = evaluate([current])
    trace = [{"round": 0, "step": None, "weights": dict(current), "objective": current_value, "accepted": True}]
    for round_number in range(1, max_rounds + 1):
        if step < min_step:
            break
        moves = neighbours(current, step, low, high)
        values = evaluate(moves) if moves else []
        best = min(range(len(moves)), key=lambda i: values[i]) if moves else None
        improved = best is not None and values[best] < current_value - tolerance
        for i, move in enumerate(moves):
            trace.append({"round": round_number, "step": step, "weights": move, "objective": values[i],
                          "accepted": improved and i == best})
        if improved:
            current, current_value = moves[best], values[best]
        if report:
            report(f"round {round_number}: step x{step:.3g}, {len(moves)} moves, best {min(values, default=math.nan):.4f}, "
                   f"{'took it' if improved else 'none better: smaller step'}; now {current_value:.4f}")
        if not improved:
            step = math.sqrt(step)
    return current, current_value, trace
