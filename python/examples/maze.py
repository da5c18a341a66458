"""A plan on a numpy maze, drawn with matplotlib (the Python chapter's figure).

    python maze.py OUT.png

The maze: 8 x 8 rooms of 8 cells (a 65 x 65 grid), doorways only on a random spanning tree
of the rooms, made with numpy. q-RRT-Connect and RRT-Connect plan from the top-left room to
the bottom-right one; tree edges and the path are drawn as the real closed-loop curves
(qrrt.curve), not as straight lines.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import qrrt


def maze(rooms=8, room=8, seed=3):
    """A perfect maze of rooms x rooms rooms: walls on every room boundary, a doorway of two
    cells only where a random spanning tree of the rooms (a depth-first walk) crosses one."""
    rng = np.random.default_rng(seed)
    n = rooms * room + 1
    a = np.zeros((n, n), dtype=bool)
    a[::room, :] = True
    a[:, ::room] = True
    seen, stack = {(0, 0)}, [(0, 0)]
    while stack:
        x, y = stack[-1]
        nxt = [(x + dx, y + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
               if 0 <= x + dx < rooms and 0 <= y + dy < rooms and (x + dx, y + dy) not in seen]
        if not nxt:
            stack.pop()
            continue
        nx, ny = nxt[rng.integers(len(nxt))]
        off = room * min(x, nx) if nx != x else room * min(y, ny)
        door = 1 + rng.integers(room - 2)
        if nx != x:  # a wall along y at column room * max(x, nx)
            a[room * ny + door:room * ny + door + 2, room * max(x, nx)] = False
        else:  # a wall along x at row room * max(y, ny)
            a[room * max(y, ny), room * nx + door:room * nx + door + 2] = False
        del off
        seen.add((nx, ny))
        stack.append((nx, ny))
    return a


def draw(ax, m, r, title):
    ax.imshow(m.to_array(), cmap="Greys", origin="upper", extent=(0, m.width, m.height, 0))
    for nodes, parents, colour in ((r.nodes, r.parents, "tab:blue"), (r.goal_nodes, r.goal_parents, "tab:orange")):
        if nodes is None:
            continue
        for child, parent in enumerate(parents):
            if child:
                # The goal tree's edges run from the child toward its parent.
                a, b = (nodes[parent], nodes[child]) if colour == "tab:blue" else (nodes[child], nodes[parent])
                c = qrrt.curve(a, b)
                ax.plot(c[:, 0], c[:, 1], color=colour, lw=0.6)
    if r.path is not None and len(r.path):
        legs = [qrrt.curve(a, b) for a, b in zip(r.path, r.path[1:])]
        c = np.concatenate(legs)
        ax.plot(c[:, 0], c[:, 1], color="tab:red", lw=2)
    ax.set_title(f"{title}: {r.oracle_calls} oracle calls", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "maze.png"
    m = qrrt.Map.from_array(maze())
    start, goal = (3.5, 3.5), (61.5, 61.5)
    fig, axes = plt.subplots(1, 2, figsize=(8, 4.2))
    for ax, algo in zip(axes, ("qrrt-connect", "rrt-connect")):
        r = qrrt.plan(m, start, goal, algo=algo, seed=2, nodes=16384)
        print(r.summary)
        # qrrt checked every tree edge against its independent f64 reference.
        assert r.json["infeasible_edges"] == 0
        draw(ax, m, r, algo)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
