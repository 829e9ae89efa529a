"""Refined S8 meshes of CalculiX's shellf plate (1 x 1 mm cantilever, clamped at x = 0), the
thickness at each node sampled from shellf's own field: the 8-node serendipity interpolation of
its *NODAL THICKNESS over its 2 x 2 elements (serendipity fields stay in the space on affine
sub-squares, so every mesh carries exactly the same thickness field).

Usage: python3 tests/data/calculix/shellf_refined.py N nodal > tests/data/calculix/shellf_refined_N.inp
(N x N elements; `const` instead of `nodal` writes the plate 0.02 thick throughout)."""
import sys
T = {1:.01,4:.01,8:.01,10:.01,13:.01,2:.03,3:.03,6:.03,9:.03,11:.03,14:.02,15:.02,17:.02,19:.02,20:.02,
     5:.02,7:.02,12:.02,16:.025,18:.025,21:.025}
XY = {1:(0,0),2:(.5,0),3:(.5,.5),4:(0,.5),5:(.25,0),6:(.5,.25),7:(.25,.5),8:(0,.25),9:(.5,1),10:(0,1),
      11:(.5,.75),12:(.25,1),13:(0,.75),14:(1,0),15:(1,.5),16:(.75,0),17:(1,.25),18:(.75,.5),19:(1,1),
      20:(1,.75),21:(.75,1)}
E = [(1,2,3,4,5,6,7,8),(4,3,9,10,7,11,12,13),(2,14,15,3,16,17,18,6),(3,15,19,9,18,20,21,11)]
NAT = [(-1,-1),(1,-1),(1,1),(-1,1),(0,-1),(1,0),(0,1),(-1,0)]
def ser(xi, eta):
    n = []
    for i,(a,b) in enumerate(NAT):
        if i < 4: n.append(.25*(1+xi*a)*(1+eta*b)*(xi*a+eta*b-1))
        elif a == 0: n.append(.5*(1-xi*xi)*(1+eta*b))
        else: n.append(.5*(1+xi*a)*(1-eta*eta))
    return n
def thick(x, y):
    for e in E:
        x0, y0 = XY[e[0]]
        if x0 - 1e-12 <= x <= x0 + .5 + 1e-12 and y0 - 1e-12 <= y <= y0 + .5 + 1e-12:
            n = ser(4*(x-x0)-1, 4*(y-y0)-1)
            return sum(a*T[k] for a,k in zip(n,e))
def deck(n, nodal=True, kind="S8"):
    g = 2*n+1; ids = {}; lines = ["*NODE, NSET=NALL"]
    for j in range(g):
        for i in range(g):
            if i % 2 and j % 2: continue
            k = len(ids)+1; ids[(i,j)] = k
            lines.append(f"{k}, {i/(2*n):.15g}, {j/(2*n):.15g}, 0")
    lines.append(f"*ELEMENT, TYPE={kind}, ELSET=EALL")
    e = 0
    for j in range(n):
        for i in range(n):
            e += 1; a, b = 2*i, 2*j
            c = [(a,b),(a+2,b),(a+2,b+2),(a,b+2),(a+1,b),(a+2,b+1),(a+1,b+2),(a,b+1)]
            lines.append(f"{e}, " + ", ".join(str(ids[p]) for p in c))
    lines.append("*NSET, NSET=FIX")
    lines += [str(ids[(0,j)]) for j in range(g)]
    lines += ["*BOUNDARY", "FIX, 1, 6", "*MATERIAL, NAME=EL", "*ELASTIC", "210000, .3", "*DENSITY", "7.8E-9"]
    lines += ["*SHELL SECTION, ELSET=EALL, MATERIAL=EL" + (", NODAL THICKNESS" if nodal else ""), "0.02"]
    if nodal:
        lines.append("*NODAL THICKNESS")
        lines += [f"{k}, {thick(i/(2*n), j/(2*n)):.15g}" for (i,j),k in ids.items()]
    lines += ["*STEP", "*FREQUENCY", "10", "*END STEP"]
    return "\n".join(lines) + "\n"
if __name__ == "__main__":
    n = int(sys.argv[1]); nodal = sys.argv[2] == "nodal"
    sys.stdout.write(deck(n, nodal, sys.argv[3] if len(sys.argv) > 3 else "S8"))
