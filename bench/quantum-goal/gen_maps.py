"""Tuning maps of issue 34 that no benchmark ships: open rooms, a maze and a narrow corridor,
as Moving AI .map files ('.' free, '@' blocked), deterministic from a seed.

    python gen_maps.py OUT_DIR SEED

rooms-64: a 64 x 64 floor cut into 4 x 4 rooms of 16 cells by one-cell walls, each wall
between two rooms opened by a door of 2 cells at a random place; maze-64: a 16 x 16 cell
maze (depth-first, random order) with 3-cell corridors and 1-cell walls, 64 x 64; corridor-64:
a serpentine corridor of width 2 through a 64 x 64 block, switching back every 4 rows.
"""
import os
import random
import sys


def write(path, rows):
    with open(path, "w") as f:
        f.write(f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n")
        for r in rows:
            f.write("".join(r) + "\n")


def rooms(rng, n=64, room=16):
    g = [["." for _ in range(n)] for _ in range(n)]
    for k in range(room, n, room):
        for i in range(n):
            g[k][i] = "@"
            g[i][k] = "@"
    for k in range(room, n, room):
        for lo in range(0, n, room):
            for horizontal in (True, False):
                d = rng.randrange(lo + 1, lo + room - 2)
                for j in (d, d + 1):
                    if horizontal:
                        g[k][j] = "."
                    else:
                        g[j][k] = "."
    return g


def maze(rng, cells=16, step=4):
    n = cells * step
    g = [["@" for _ in range(n)] for _ in range(n)]
    seen = [[False] * cells for _ in range(cells)]

    def carve(cx, cy):
        for y in range(cy * step, cy * step + step - 1):
            for x in range(cx * step, cx * step + step - 1):
                g[y][x] = "."

    stack = [(0, 0)]
    seen[0][0] = True
    carve(0, 0)
    while stack:
        cx, cy = stack[-1]
        nxt = [(cx + dx, cy + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
               if 0 <= cx + dx < cells and 0 <= cy + dy < cells and not seen[cy + dy][cx + dx]]
        if not nxt:
            stack.pop()
            continue
        nx, ny = rng.choice(nxt)
        seen[ny][nx] = True
        carve(nx, ny)
        # Open the wall between the two cells.
        for y in range(min(cy, ny) * step, max(cy, ny) * step + step - 1):
            for x in range(min(cx, nx) * step, max(cx, nx) * step + step - 1):
                g[y][x] = "."
        stack.append((nx, ny))
    return g


def corridor(n=64, width=2, period=4):
    g = [["@" for _ in range(n)] for _ in range(n)]
    y, right = 0, True
    while y + width <= n:
        for yy in range(y, y + width):
            for x in range(0, n):
                g[yy][x] = "."
        if y + period + width <= n:
            x = n - 1 if right else 0
            for yy in range(y, y + period + width):
                for xx in ((x - 1, x) if right else (x, x + 1)):
                    g[yy][xx] = "."
        # The rows between two legs stay blocked, but for the turn.
        for yy in range(y + width, min(y + period, n)):
            for x in range(0, n):
                if not ((right and x >= n - 2) or (not right and x <= 1)):
                    g[yy][x] = "@"
        y += period
        right = not right
    return g


def main():
    out, seed = sys.argv[1], int(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    rng = random.Random(seed)
    write(f"{out}/rooms-64.map", rooms(rng))
    write(f"{out}/maze-64.map", maze(rng))
    write(f"{out}/corridor-64.map", corridor())


main()
