# YADE 2023.02a (Debian package `yade`) JCFpm run of a small bonded grain between two plates,
# producing the sample data fragkit's YADE importer is tested on. Run by make_sample.sh:
#   yade -n -x run_jcfpm.py BALLS.txt OUTDIR
# Writes OUTDIR/balls.txt (export.text of the initial ball list), OUTDIR/cracks_sample.txt
# (JCFpm's recordCracks file) and OUTDIR/yade_summary.json (what YADE itself counted).
import json, math, sys
from yade import export

balls_file, out = sys.argv[1], sys.argv[2]
INT_R = 1.001          # interactionDetectionFactor: bonds where distance <= INT_R (r1 + r2)
SPEED = 0.05           # per platen [m/s]
STOP_FRACTION = 0.6    # stop once the load is below this x peak

O.materials.append(JCFpmMat(young=0.14e9, poisson=1.0, frictionAngle=math.atan(0.5), density=2400,
                            tensileStrength=1.3e6, cohesion=2.0e6, label='grain'))
O.materials.append(FrictMat(young=0.14e9, poisson=1.0, frictionAngle=0, density=0, label='platen'))
for line in open(balls_file):
    line = line.split('#')[0].split()
    if len(line) == 4:
        x, y, z, r = map(float, line)
        O.bodies.append(sphere((x, y, z), r, material='grain'))
ymax = max(b.state.pos[1] + b.shape.radius for b in O.bodies)
ymin = min(b.state.pos[1] - b.shape.radius for b in O.bodies)
top = O.bodies.append(wall((0, ymax, 0), axis=1, sense=-1, material='platen'))
bottom = O.bodies.append(wall((0, ymin, 0), axis=1, sense=1, material='platen'))
export.text(out + '/balls.txt')

law = Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(recordCracks=True, Key='sample', label='law')
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=INT_R, label='bo'), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=INT_R, label='ig'),
                     Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1),
                     Ip2_FrictMat_FrictMat_FrictPhys()],
                    [law, Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.7),
]
O.dt = 0.5 * PWaveTimeStep()
O.step()  # bonds form on this step
bo.aabbEnlargeFactor = ig.interactionDetectionFactor = 1.0
bonds0 = [(i.id1, i.id2) for i in O.interactions
          if isinstance(i.phys, JCFpmPhys) and i.phys.isCohesive]
for w, s in ((top, -1), (bottom, 1)):
    O.bodies[w].state.vel = (0, s * SPEED, 0)
peak = 0.0
while True:
    O.run(50, True)
    load = abs(O.forces.f(top)[1])
    peak = max(peak, load)
    if peak > 10 and load < STOP_FRACTION * peak:
        break
    if O.iter > 200000:
        break

# YADE's own fragment count: components of the graph of bonds still cohesive.
parent = list(range(len(O.bodies)))
def find(a):
    while parent[a] != a:
        parent[a] = parent[parent[a]]
        a = parent[a]
    return a
intact = 0
for i in O.interactions:
    if isinstance(i.phys, JCFpmPhys) and i.phys.isCohesive:
        intact += 1
        parent[find(i.id1)] = find(i.id2)
spheres = [b.id for b in O.bodies if isinstance(b.shape, Sphere)]
sizes = {}
for b in spheres:
    sizes[find(b)] = sizes.get(find(b), 0) + 1
big = sorted(sizes.values(), reverse=True)
json.dump({'balls': len(spheres), 'bonds': len(bonds0), 'bonds_intact_at_end': intact,
           'broken_tensile': law.nbTensCracks, 'broken_shear': law.nbShearCracks,
           'fragments': len(big), 'fragment_sizes': big,
           'main_fragments_5pct': sum(1 for s in big if s >= 0.05 * len(spheres)),
           'peak_load_N': peak, 'iterations': O.iter, 'dt_s': O.dt, 'interaction_factor': INT_R,
           'yade_version': version},
          open(out + '/yade_summary.json', 'w'), indent=1)
