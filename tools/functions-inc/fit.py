#!/usr/bin/env python3
"""Fits a polynomial (monomials up to degree DEG) to POV-Ray's values of
functions.inc internals that take only a field strength, evaluated at 400
random points with field strength 0.001:

    tools/functions-inc/fit.py f_cushion,f_odd [DEG] > fit.txt
    tools/functions-inc/fit_to_rust.py fit.txt   # Rust match arms and tables
"""
import subprocess, sys, random, itertools
import numpy as np
names=sys.argv[1].split(',')
deg=int(sys.argv[2]) if len(sys.argv)>2 else 8
P0=0.001
# FIT_PARAMS='0.001,3' gives all parameters (the first one is divided out).
import os
PARAMS=os.environ.get('FIT_PARAMS', str(P0))
P0=float(PARAMS.split(',')[0])
random.seed(1)
pts=[(random.uniform(-1.2,1.2),random.uniform(-1.2,1.2),random.uniform(-1.2,1.2)) for _ in range(400)]
lines=['#include "functions.inc"']
for n in names:
    for i,p in enumerate(pts):
        lines.append(f'#debug concat("{n} {i} ", str({n}({p[0]!r},{p[1]!r},{p[2]!r},{PARAMS}),0,15), "\\n")')
open('/tmp/fn/fit.pov','w').write('\n'.join(lines)+'\n')
r=subprocess.run(['povray','+I/tmp/fn/fit.pov','+W1','+H1','-D','-V','+L/usr/share/povray-3.7/include','-O/tmp/fn/p.png'],capture_output=True,text=True)
vals={}
for l in (r.stdout+r.stderr).splitlines():
    s=l.split()
    if len(s)==3 and s[0] in names: vals[(s[0],int(s[1]))]=float(s[2])/P0
mons=[(a,b,c) for d in range(deg+1) for a in range(d+1) for b in range(d+1-a) for c in [d-a-b]]
A=np.array([[x**a*y**b*z**c for (a,b,c) in mons] for (x,y,z) in pts])
for n in names:
    v=np.array([vals[(n,i)] for i in range(len(pts))])
    ok=np.abs(v)<10/P0*0.999
    coef,res,rk,sv=np.linalg.lstsq(A[ok],v[ok],rcond=None)
    resid=np.abs(A[ok]@coef-v[ok]).max()
    terms=[]
    for (a,b,c),k in zip(mons,coef):
        if abs(k)>1e-7:
            terms.append(f"{k:+.6f}*x^{a}y^{b}z^{c}")
    print(n, 'resid', resid, 'n', ok.sum()); print('   ',' '.join(terms))
    if resid < 1e-6:
        def mono(a,b,c):
            f=[]
            for v,e in (('x',a),('y',b),('z',c)):
                if e==1: f.append(v)
                elif e>1: f.append(f'{v}{e}')
            return '*'.join(f)
        parts=[]
        for (a,b,c),k in zip(mons,coef):
            if abs(k)>1e-7:
                kr=round(k,6)
                m=mono(a,b,c)
                parts.append(f"{kr!r}" + (f" * {m}" if m else ""))
        print("RUST", n, " + ".join(parts).replace("+ -","- "))
