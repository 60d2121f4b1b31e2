"""The split of the bar's bodies into a coarse and a fine time-step group.

Multi-time-stepping (``macro.bar.kernels.advance``; docs/model/solver.md
"Multi-time-stepping") advances group 0 at its step H and group 1 at its step h <= H.
:func:`split_by_stable_step` assigns whole bodies (the bodies joined by tie contacts as
one cluster) and chooses the split that minimises the modelled cost per unit simulated
time

    cost = (n_fine + w n_nodes) / h + (n_coarse + w n_nodes) / H

over the thresholds between the clusters' stable steps (a cluster's step: the smallest
of its elements and of the penalty contacts that touch it), h and H the smallest step of
each group, n the element counts and w =
NODE_COST the cost of a node's kick and drift in units of an element update (each fine
step moves every node). One group is a candidate, so a split is taken only where it pays
(by MIN_GAIN). A penalty contact is fine when it touches a fine body.
Why whole bodies (measured on the 130 m/s paper scene, docs/performance_impact.md): a
group boundary inside a body, where the stress wave crosses it, adds an energy error of
impulse multi-time-stepping of 0.46 % at dt_safety = 0.8 (0.17 % at 0.5: it scales with
H^2); at a penalty contact between the groups as stiff as its elements it is 0.08 %. A penalty
contact stiffer than the coarse step between two coarse bodies (the paper's K1 = 1e16
N/m3) pumped 3.0 %, a tie between the groups 3.7 %: hence a contact's step counts for the
bodies on both sides, and ties never cross the groups.
"""

from __future__ import annotations

import numpy as np

NODE_COST = 0.05
"""Cost of one node's kick + drift relative to one element update (measured: ~1-3 ns
against 50-300 ns per element)."""
MIN_GAIN = 1.2
"""A split is taken only if it cuts the modelled cost by at least this factor."""


def _tie_clusters(n_bodies, contact_body_a, contact_body_b, tie):
    """Cluster index of every body: consecutive bodies joined by a tie share one."""
    cluster = np.arange(n_bodies)
    for a, b in sorted(zip(contact_body_a[tie], contact_body_b[tie], strict=True)):
        cluster[cluster == cluster[b]] = cluster[a]
    return cluster


def split_by_stable_step(dt_elem, elem_body, contacts, n_nodes):
    """(fine element mask, fine contact mask) from the unscaled stable steps [s] of the
    elements and of the contacts (``contacts``: the solver's Contacts table; dt inf for a
    tie); all False means one group."""
    dt_elem = np.asarray(dt_elem, dtype=np.float64)
    n_bodies = int(elem_body.max()) + 1 if elem_body.size else 0
    c_dt = np.asarray(contacts.dt, dtype=np.float64)
    c_body_a, c_body_b = elem_body[contacts.ea], elem_body[contacts.eb]
    tie = np.isinf(c_dt)
    pen = ~tie
    none = (np.zeros(dt_elem.size, dtype=bool), np.zeros(c_dt.size, dtype=bool))
    cluster = _tie_clusters(n_bodies, c_body_a, c_body_b, tie)
    ids = np.unique(cluster)
    if ids.size < 2:
        return none
    elem_cluster = cluster[elem_body]
    touch = [pen & ((cluster[c_body_a] == c) | (cluster[c_body_b] == c)) for c in ids]
    dt_cl = np.array([min(dt_elem[elem_cluster == c].min(), c_dt[t].min(initial=np.inf))
                      for c, t in zip(ids, touch, strict=True)])
    n_cl = np.array([np.count_nonzero(elem_cluster == c) for c in ids])
    h_all = min(dt_cl.min(), c_dt[pen].min(initial=np.inf))
    w = NODE_COST * n_nodes
    best_cost, best = (dt_elem.size + w) / h_all, None
    for threshold in np.unique(dt_cl)[1:]:
        fine_ids = ids[dt_cl < threshold]
        fine_b = np.isin(cluster, fine_ids)
        fine_c = pen & (fine_b[c_body_a] | fine_b[c_body_b])
        H = dt_cl[dt_cl >= threshold].min()
        h = dt_cl[dt_cl < threshold].min()
        n_f = int(n_cl[dt_cl < threshold].sum())
        cost = (n_f + w) / h + (dt_elem.size - n_f + w) / H
        if cost * MIN_GAIN < best_cost:
            best_cost, best = cost, (fine_b[elem_body], fine_c)
    return none if best is None else best
