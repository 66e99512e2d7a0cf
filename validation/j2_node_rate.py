"""Node rate of a J2 coast around Mars, by an independent SciPy integration.

The same orbit as crates/ascent/tests/it/j2_coast.rs (the `mars` preset's mu, R and J2; circular
at 200 km, inclination 25 deg, starting at the ascending node on the x axis), integrated with
SciPy's DOP853 at rtol 1e-12 in a rewrite of the J2 acceleration that shares no code with the
crate. Prints the least-squares node rate over 10 orbits (samples every 20 s), the first-order
analytic rate from the averaged osculating elements, and their relative difference (+0.58 %:
first-order theory with averaged osculating elements, not integration error).

    /tmp/venv/bin/python validation/j2_node_rate.py
"""
import numpy as np
from scipy.integrate import solve_ivp
mu=4.28283750e13; R=3396.19e3; J2=1.956608e-3*(3396.0/3396.19)**2
r0=R+200e3; inc=np.radians(25); v0=np.sqrt(mu/r0); P=2*np.pi*np.sqrt(r0**3/mu)
def f(t,y):
    r=y[:3]; rn=np.linalg.norm(r); z=r[2]
    a=-mu*r/rn**3
    k=-1.5*J2*mu*R**2/rn**5; zz=5*z*z/rn**2
    a=a+k*np.array([r[0]*(1-zz),r[1]*(1-zz),r[2]*(3-zz)])
    return np.concatenate([y[3:],a])
y0=[r0,0,0,0,v0*np.cos(inc),v0*np.sin(inc)]
ts=np.append(np.arange(0,10*P,20.0),10*P)  # the flight also records its end
sol=solve_ivp(f,(0,10*P),y0,method='DOP853',rtol=1e-12,atol=1e-9,t_eval=ts)
Y=sol.y.T
h=np.cross(Y[:,:3],Y[:,3:]); node=np.unwrap(np.arctan2(h[:,0],-h[:,1]))
slope=np.polyfit(ts,node,1)[0]
rn=np.linalg.norm(Y[:,:3],axis=1); v2=np.sum(Y[:,3:]**2,axis=1); a=-mu/(2*(v2/2-mu/rn))
ev=((v2-mu/rn)[:,None]*Y[:,:3]-np.sum(Y[:,:3]*Y[:,3:],axis=1)[:,None]*Y[:,3:])/mu; e=np.linalg.norm(ev,axis=1)
i=np.arccos(h[:,2]/np.linalg.norm(h,axis=1))
am,em,im=a.mean(),e.mean(),i.mean(); p=am*(1-em**2)
rate=-1.5*np.sqrt(mu/am**3)*J2*(R/p)**2*np.cos(im)
print(slope,rate,slope/rate-1, am-r0, em)
