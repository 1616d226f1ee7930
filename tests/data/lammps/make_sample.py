#!/usr/bin/python3
# Hand-built LAMMPS BPM sample (Debian's LAMMPS has no BPM package, so no real run made it).
#   /usr/bin/python3 tests/data/lammps/make_sample.py      (from the repository root)
# Takes the 267-ball grain of tests/data/yade/balls.txt and writes, in the formats LAMMPS uses:
#   grain.data   - a data file, atom style bpm/sphere (id type molecule diameter density x y z),
#                  atoms listed in shuffled order with non-contiguous ids, and a Bonds section
#                  on every pair with surface gap <= 2e-6 m;
#   broken.dump  - a `dump local` of fix store/local with columns time id1 id2 x y z, as
#                    bond_style bpm/rotational store/local brkbond 100 time id1 id2 x y z
#                    dump 1 all local 100 broken.dump f_brkbond[1] f_brkbond[2] ... [6]
#                  writes it: every bond crossing the plane x = 0 breaks (a planted diametral
#                  split), over three dump blocks;
#   sample_summary.json - what this script itself counts (balls, bonds, breaks, fragments).
import json, math, random

random.seed(3)
balls = []
for line in open('tests/data/yade/balls.txt'):
    f = line.split('#')[0].split()
    if len(f) == 4:
        balls.append(tuple(map(float, f)))
n = len(balls)
ids = [10 + 3 * k for k in range(n)]
bonds = []
for i in range(n):
    for j in range(i + 1, n):
        xi, xj = balls[i], balls[j]
        d = math.dist(xi[:3], xj[:3])
        if d - xi[3] - xj[3] <= 2e-6:
            bonds.append((i, j))
order = list(range(n))
random.shuffle(order)
with open('tests/data/lammps/grain.data', 'w') as f:
    f.write('LAMMPS data file: hand-built fragkit sample (tests/data/lammps/make_sample.py)\n\n')
    f.write(f'{n} atoms\n{len(bonds)} bonds\n1 atom types\n1 bond types\n\n')
    f.write('-0.02 0.02 xlo xhi\n-0.02 0.02 ylo yhi\n-0.02 0.02 zlo zhi\n\n')
    f.write('Atoms # bpm/sphere\n\n')
    for k in order:
        x, y, z, r = balls[k]
        f.write(f'{ids[k]} 1 1 {2 * r!r} 2400 {x!r} {y!r} {z!r} 0 0 0\n')
    f.write('\nBonds\n\n')
    for b, (i, j) in enumerate(bonds):
        f.write(f'{b + 1} 1 {ids[j]} {ids[i]}\n')  # either order: LAMMPS does not sort them
broken = [(i, j) for i, j in bonds if (balls[i][0] < 0) != (balls[j][0] < 0)]
random.shuffle(broken)
blocks = [broken[:len(broken) // 3], broken[len(broken) // 3:2 * len(broken) // 3],
          broken[2 * len(broken) // 3:]]
with open('tests/data/lammps/broken.dump', 'w') as f:
    for s, block in enumerate(blocks):
        step = 1000 * (s + 1)
        f.write(f'ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(block)}\n')
        f.write('ITEM: BOX BOUNDS ss ss ss\n-0.02 0.02\n-0.02 0.02\n-0.02 0.02\n')
        f.write('ITEM: ENTRIES ' + ' '.join(f'f_brkbond[{c}]' for c in range(1, 7)) + '\n')
        for i, j in block:
            xi, xj = balls[i], balls[j]
            p = [(a + b) / 2 for a, b in zip(xi[:3], xj[:3])]
            f.write(f'{step * 1e-6!r} {ids[i]} {ids[j]} {p[0]!r} {p[1]!r} {p[2]!r}\n')
parent = list(range(n))
def find(a):
    while parent[a] != a:
        parent[a] = parent[parent[a]]
        a = parent[a]
    return a
cut = set(broken)
for i, j in bonds:
    if (i, j) not in cut:
        parent[find(i)] = find(j)
sizes = {}
for k in range(n):
    sizes[find(k)] = sizes.get(find(k), 0) + 1
big = sorted(sizes.values(), reverse=True)
json.dump({'balls': n, 'bonds': len(bonds), 'breaks': len(broken), 'fragments': len(big),
           'main_fragments_5pct': sum(1 for s in big if s >= 0.05 * n), 'fragment_sizes': big,
           'columns': 'time,id1,id2,x,y,z'},
          open('tests/data/lammps/sample_summary.json', 'w'), indent=1)
