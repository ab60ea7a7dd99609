"""Independent oracles for the statistics, the Gaussian distances and the cost.

- Wilson intervals and the exact McNemar test against ``scipy.stats.binomtest``; quartiles
  against ``statistics.quantiles``; the paired helpers and the paired table against plain counts.
- The Bhattacharyya coefficient and H^2 against Monte-Carlo integration with
  ``scipy.stats.multivariate_normal`` and against a dense block-diagonal formula, including
  headings that differ across +-pi.
- Every cost term and trajectory rule against a step-by-step hand enumeration on tiny
  trajectories (collision at the first / last state, goal and collision at the same state, the
  latch start).
"""

from __future__ import annotations

import math
import statistics

import numpy as np
import pytest
from scipy import stats as sps

from uge_mpc_ros.bench.paired import paired_table
from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.gaussian import (from_matrix, hellinger_sq, log_bhattacharyya, log_det,
                                  pairwise_log_bhattacharyya)
from uge_mpc_ros.stats import mcnemar, median_iqr, paired_counts, wilson


# -- stats ----------------------------------------------------------------------------------------
def test_wilson_matches_scipy_for_every_count_up_to_60() -> None:
    for n in range(1, 61):
        for k in range(n + 1):
            ci = sps.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
            low, high = wilson(k, n)
            assert low == pytest.approx(ci.low, abs=1e-12) and high == pytest.approx(ci.high, abs=1e-12), (k, n)
            assert 0.0 <= low <= k / n <= high <= 1.0
    assert wilson(0, 7)[0] == 0.0 and wilson(7, 7)[1] == 1.0  # exact ends
    assert all(math.isnan(v) for v in wilson(0, 0))
    for k, n in ((-1, 5), (6, 5), (1, -1)):
        with pytest.raises(ValueError):
            wilson(k, n)


def test_exact_mcnemar_matches_scipys_two_sided_binomial_test() -> None:
    for n in range(1, 50):
        for a in range(n + 1):
            ref = sps.binomtest(a, n, 0.5, alternative="two-sided").pvalue
            assert mcnemar(a, n - a) == pytest.approx(ref, rel=1e-12, abs=1e-15), (a, n - a)
            assert mcnemar(a, n - a) == mcnemar(n - a, a)
    assert mcnemar(0, 0) == 1.0
    assert mcnemar(5, 5) == 1.0  # a tie: the two tails overlap, capped at 1
    with pytest.raises(ValueError):
        mcnemar(-1, 3)


def test_paired_counts_and_quartiles_against_plain_counts() -> None:
    rng = np.random.default_rng(307)
    for _ in range(50):
        keys_a = {(int(w), int(s)) for w, s in rng.integers(0, 4, (12, 2))}
        keys_b = {(int(w), int(s)) for w, s in rng.integers(0, 4, (12, 2))}
        a = {k: bool(rng.random() < 0.6) for k in keys_a}
        b = {k: bool(rng.random() < 0.4) for k in keys_b}
        shared = keys_a & keys_b
        expected = (sum(1 for k in shared if a[k] and not b[k]), sum(1 for k in shared if b[k] and not a[k]),
                    len(shared))
        assert paired_counts(a, b) == expected
        values = rng.normal(5, 2, int(rng.integers(1, 15)))
        med, q1, q3 = median_iqr(values)
        if len(values) >= 2:
            ref_q1, ref_med, ref_q3 = statistics.quantiles(values, n=4, method="inclusive")
            assert (med, q1, q3) == pytest.approx((ref_med, ref_q1, ref_q3), abs=1e-12)
        assert med == pytest.approx(statistics.median(values))
    assert median_iqr([]) is None


def test_paired_table_rows_match_plain_counts_and_scipy() -> None:
    rng = np.random.default_rng(311)
    trials = []
    for method in ("uge", "mppi", "svmpc"):
        for world in ("w1", "w2"):
            for seed in range(int(rng.integers(5, 9))):
                trials.append({"method": method, "world": world, "seed": seed, "success": bool(rng.random() < 0.5)})
    table = paired_table(trials, ["uge", "mppi", "svmpc"])
    rows = [line.strip("|").split("|") for line in table.splitlines()[2:]]
    seen = 0
    for other, where, shared, only_ref, only_other, p in ([c.strip() for c in r] for r in rows):
        pick = (lambda t: True) if where == "all" else (lambda t: t["world"] == where)
        ref = {(t["world"], t["seed"]): t["success"] for t in trials if t["method"] == "uge" and pick(t)}
        oth = {(t["world"], t["seed"]): t["success"] for t in trials if t["method"] == other and pick(t)}
        keys = ref.keys() & oth.keys()
        a = sum(ref[k] and not oth[k] for k in keys)
        b = sum(oth[k] and not ref[k] for k in keys)
        assert (int(shared), int(only_ref), int(only_other)) == (len(keys), a, b)
        expected_p = 1.0 if a + b == 0 else sps.binomtest(a, a + b, 0.5).pvalue
        assert float(p) == pytest.approx(expected_p, rel=2e-3)
        seen += 1
    assert seen == 2 * 3  # two other methods x (two worlds + all)


# -- Gaussian distances ------------------------------------------------------------------------------
def random_spd(rng: np.random.Generator, scale: float = 0.05) -> np.ndarray:
    m = rng.normal(size=(3, 3)) * scale
    return m @ m.T + np.diag(rng.uniform(0.2, 1.0, 3)) * scale ** 2 * 4


def monte_carlo_bc(mu_a, cov_a, mu_b, cov_b, rng, n: int = 200_000) -> float:
    """BC = E_{x~a}[sqrt(q_b(x) / q_a(x))]."""
    pa = sps.multivariate_normal(mu_a, cov_a)
    pb = sps.multivariate_normal(mu_b, cov_b)
    x = pa.rvs(size=n, random_state=rng)
    return float(np.mean(np.exp(0.5 * (pb.logpdf(x) - pa.logpdf(x)))))


def test_per_step_bhattacharyya_matches_monte_carlo_with_scipy() -> None:
    rng = np.random.default_rng(313)
    for trial in range(6):
        ca, cb = random_spd(rng), random_spd(rng)
        mu_a = rng.normal(0, 0.05, 3)
        mu_b = mu_a + rng.normal(0, 0.08, 3)
        got = float(log_bhattacharyya(mu_a[None], from_matrix(ca)[None], mu_b[None], from_matrix(cb)[None]))
        bc = monte_carlo_bc(mu_a, ca, mu_b, cb, rng)
        assert 0.05 < bc < 0.95  # neither identical nor disjoint: a real comparison
        assert math.exp(got) == pytest.approx(bc, abs=0.01), trial
        assert float(hellinger_sq(np.array(got))) == pytest.approx(1 - bc, abs=0.01)


def test_heading_difference_across_pi_is_the_short_way() -> None:
    rng = np.random.default_rng(317)
    ca, cb = random_spd(rng), random_spd(rng)
    mu_a = np.array([0.0, 0.0, math.pi - 0.03])
    mu_b = np.array([0.02, -0.01, -math.pi + 0.02])  # 0.05 rad apart across +-pi
    near = mu_b.copy()
    near[2] += 2 * math.pi  # the same heading written within 0.05 of mu_a
    got = float(log_bhattacharyya(mu_a[None], from_matrix(ca)[None], mu_b[None], from_matrix(cb)[None]))
    bc = monte_carlo_bc(mu_a, ca, near, cb, rng)
    assert math.exp(got) == pytest.approx(bc, abs=0.01)
    for k in (-3, -1, 1, 2):
        shifted = mu_b + np.array([0, 0, 2 * math.pi * k])
        assert float(log_bhattacharyya(mu_a[None], from_matrix(ca)[None], shifted[None],
                                       from_matrix(cb)[None])) == pytest.approx(got, abs=1e-9)
    # A heading difference of exactly pi either way: the same (pi and -pi are one angle).
    for d in (math.pi, -math.pi, 3 * math.pi):
        b = mu_a + np.array([0, 0, d])
        v = float(log_bhattacharyya(mu_a[None], from_matrix(ca)[None], b[None], from_matrix(cb)[None]))
        b2 = mu_a + np.array([0, 0, math.pi])
        v2 = float(log_bhattacharyya(mu_a[None], from_matrix(ca)[None], b2[None], from_matrix(cb)[None]))
        assert v == pytest.approx(v2, rel=1e-9)


def dense_trajectory_log_bc(mu_a, cov_a6, mu_b, cov_b6) -> float:
    """Textbook log BC on the full block-diagonal 3(T+1)-dim Gaussians, headings wrapped."""
    def block(c6):
        blocks = [np.array([[c[0], c[3], c[4]], [c[3], c[1], c[5]], [c[4], c[5], c[2]]]) for c in c6]
        n = 3 * len(blocks)
        m = np.zeros((n, n))
        for i, b in enumerate(blocks):
            m[3 * i:3 * i + 3, 3 * i:3 * i + 3] = b
        return m
    sa, sb = block(cov_a6), block(cov_b6)
    s = 0.5 * (sa + sb)
    d = (mu_a - mu_b).copy()
    d[:, 2] = [math.remainder(v, 2 * math.pi) for v in d[:, 2]]
    d = d.ravel()
    return float(0.25 * np.linalg.slogdet(sa)[1] + 0.25 * np.linalg.slogdet(sb)[1]
                 - 0.5 * np.linalg.slogdet(s)[1] - 0.125 * d @ np.linalg.solve(s, d))


@pytest.mark.parametrize("skip", [-1, 0, 1])
def test_pairwise_table_matches_the_dense_block_diagonal_formula(skip: int) -> None:
    rng = np.random.default_rng(331 + skip)
    steps, groups, members, particles = 5, 3, 2, 4
    def trajs(shape):
        mu = rng.normal(0, 0.3, shape + (steps, 3))
        mu[..., 2] = rng.uniform(-math.pi, math.pi, shape + (steps,))
        cov = np.array([[from_matrix(random_spd(rng, 0.2)) for _ in range(steps)]
                        for _ in range(int(np.prod(shape)))]).reshape(shape + (steps, 6))
        return mu, cov
    c_mu, c_cov = trajs((groups, members))
    mu, cov = trajs((particles,))
    got = pairwise_log_bhattacharyya(c_mu, c_cov, mu, cov, skip=skip)
    for g in range(groups):
        for m in range(members):
            for n in range(particles):
                if skip >= 0 and n == g + skip:
                    continue  # left out for a caller that masks its own particle
                ref = dense_trajectory_log_bc(c_mu[g, m], c_cov[g, m], mu[n], cov[n])
                assert got[g, m, n] == pytest.approx(ref, rel=1e-9, abs=1e-9)
    assert np.all(np.isfinite(log_det(cov)))


# -- cost -------------------------------------------------------------------------------------------
POINT = CircleFootprint((0.0,), 0.01)


def strip(marked=()) -> Costmap:
    """Cells of 0.1 m, x from 0 to 6, y in [-0.5, 0.5); ``marked`` columns are walls; a point
    footprint without inflation, so C_obs is 1 in a marked column and exactly 0 elsewhere."""
    occ = np.zeros((10, 60), bool)
    for c in marked:
        occ[:, c] = True
    return Costmap(occ, 0.1, (0.0, -0.5), POINT, InflationConfig(inflation_radius=0.0), outside_cost=0.0)


def hand_cost(xs, controls, marked, goal_x, cfg: CostConfig, previous=None,
              decel: float = math.inf) -> tuple[float, bool, bool, int]:
    """Walk the states one by one, as the paper's definition reads (and the braking clearance:
    the cell one stopping distance v^2 / (2 decel) ahead of x_t, behind when reversing)."""
    total, collided, reached, end = 0.0, False, False, len(xs) - 1
    frozen = None
    for t, x in enumerate(xs):
        hit = math.floor(x / 0.1) in marked
        dist = abs(x - goal_x)
        if hit and frozen is None:
            frozen = dist  # d_c, the distance at the first colliding state
            collided = True
        if frozen is not None:
            state_cost = cfg.lambda_obs * cfg.c_collided + cfg.lambda_dist * frozen
        else:
            state_cost = cfg.lambda_dist * dist
        if t > 0:  # the control leading to state t
            u_prev = (controls[t - 2] if t >= 2 else (previous if previous is not None else controls[0]))
            change = np.asarray(controls[t - 1]) - np.asarray(u_prev)
            state_cost += cfg.lambda_u * float(change @ change)
            v = float(controls[t - 1][0])
            if math.isfinite(decel):
                ahead = x + math.copysign(v * v / (2 * decel), v)
                state_cost += cfg.lambda_brake * (math.floor(ahead / 0.1) in marked and 0 <= ahead < 6.0)
        total += state_cost
        if frozen is None and dist <= cfg.goal_radius:
            reached, end = True, t
            break
    return total, collided, reached, end


@pytest.mark.parametrize("xs, marked, goal_x", [
    ([0.05, 0.15, 0.25, 0.35], (1,), 5.0),  # the latch starts at state 1
    ([0.15, 0.25, 0.35, 0.45], (1,), 5.0),  # collision at state 0
    ([0.05, 0.15, 0.25, 0.35], (3,), 5.0),  # collision at the last state only
    ([0.05, 0.15, 0.25, 0.35], (2,), 0.25),  # goal and collision in the same state: a collision
    ([0.05, 0.15, 0.25, 0.35], (3,), 0.15),  # goal at state 1, the wall after it does not count
    ([0.55, 0.45, 0.35, 0.25], (), 0.5),  # goal at state 0
    ([0.05, 0.15, 0.25, 0.35], (1, 2), 0.3),  # goal region entered after a collision: not reached
    ([0.0625, 0.1875, 0.3125, 0.375], (), 0.625),  # exactly on the goal radius (dyadic): reached
    ([0.0625, 0.1875, 0.3125, float(np.nextafter(0.375, 0.0))], (), 0.625),  # one ulp outside: not
])
@pytest.mark.parametrize("previous", [None, (0.4, 0.1)])
def test_cost_terms_and_rules_match_a_step_by_step_hand_enumeration(xs, marked, goal_x, previous) -> None:
    cfg = CostConfig(lambda_obs=100.0, lambda_dist=3.0, lambda_u=2.0, c_collided=7.0, goal_radius=0.25)
    rng = np.random.default_rng(int(1000 * sum(xs)) + len(marked))
    controls = rng.uniform(-1, 1, (len(xs) - 1, 2))
    states = np.array([[[x, 0.0, 0.0] for x in xs]])
    res = trajectory_cost(states, controls[None], strip(marked), np.array([goal_x, 0.0]), cfg,
                          previous_command=None if previous is None else np.array(previous), breakdown=True)
    total, collided, reached, end = hand_cost(xs, controls, set(marked), goal_x, cfg,
                                              None if previous is None else np.array(previous))
    assert float(res.total[0]) == pytest.approx(total, rel=1e-12)
    assert (bool(res.collided[0]), bool(res.reached[0]), int(res.end_index[0])) == (collided, reached, end)
    assert sum(res.breakdown(0).values()) == pytest.approx(total, rel=1e-12)
    assert float(res.min_goal_distance[0]) == pytest.approx(min(abs(x - goal_x) for x in xs[:end + 1]))


def test_random_batches_match_the_hand_enumeration() -> None:
    rng = np.random.default_rng(337)
    cfg = CostConfig(lambda_obs=10.0, lambda_dist=1.5, lambda_u=0.7, c_collided=3.0, goal_radius=0.3,
                     lambda_brake=4.0)
    braking_seen = 0
    for trial in range(20):
        decel = math.inf if trial % 4 == 0 else 2.5
        marked = tuple(int(c) for c in rng.choice(60, int(rng.integers(0, 4)), replace=False))
        goal_x = float(rng.uniform(0, 6))
        xs = np.clip(np.cumsum(rng.normal(0.1, 0.25, (16, 9)), axis=1), 0.001, 5.999)
        controls = rng.normal(0, 1, (16, 8, 2))
        states = np.stack([xs, np.zeros_like(xs), np.zeros_like(xs)], axis=-1)
        previous = rng.normal(0, 1, 2)
        res = trajectory_cost(states, controls, strip(marked), np.array([goal_x, 0.0]), cfg,
                              previous_command=previous, braking_decel=decel)
        for b in range(16):
            total, collided, reached, end = hand_cost(list(xs[b]), controls[b], set(marked), goal_x, cfg, previous,
                                                      decel)
            assert float(res.total[b]) == pytest.approx(total, rel=1e-10)
            assert (bool(res.collided[b]), bool(res.reached[b]), int(res.end_index[b])) == (collided, reached, end)
            braking_seen += total != hand_cost(list(xs[b]), controls[b], set(marked), goal_x, cfg, previous)[0]
    assert braking_seen >= 5  # the braking clearance did cost something in some rows
