#!/usr/bin/env python3
"""Turns the RUST lines of fit.py output into match arms and coefficient
tables for crates/scene/src/function.rs."""
import subprocess,re,sys
ids={m[0]:int(m[1]) for m in re.findall(r"#declare (f_\w+) = function \{ internal\((\d+)\) \}", open('/usr/share/povray-3.7/include/functions.inc').read())}
out=open(sys.argv[1]).read()
consts=[]; arms=[]
for line in out.splitlines():
    if not line.startswith('RUST'): continue
    _,name,expr=line.split(' ',2)
    expr=re.sub(r'np\.float64\(([^)]*)\)',r'\1',expr)
    terms=[]
    for t in expr.replace(' - ',' + -').split(' + '):
        t=t.strip(); parts=t.split(' * ')
        k=float(parts[0]); e={'x':0,'y':0,'z':0}
        if len(parts)>1:
            for f in parts[1].split('*'):
                e[f[0]]=int(f[1:]) if len(f)>1 else 1
        terms.append(f"({k!r}, {e['x']}, {e['y']}, {e['z']})")
    cname=name[2:].upper()
    consts.append(f"/// {name}: measured coefficients (x, y, z exponents).\nconst {cname}: &[(f64, i32, i32, i32)] = &[{', '.join(terms)}];")
    arms.append(f"        // {name}(x,y,z, field strength)\n        {ids[name]} => field(g(3) * poly(x, y, z, {cname})),")
print('\n'.join(arms)); print('=====');print('\n'.join(consts))
