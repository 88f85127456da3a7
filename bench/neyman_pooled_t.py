# Pooled two-sample t test power: equal vs Neyman (n ∝ σ) allocation; sigma 1 and 3, delta 1.5, N = 40.
import random, math
random.seed(5)
def tcrit(df):  # two-sided 0.05 via bisection on Student t cdf (regularized incomplete beta by continued fraction is long; use normal approx + Cornish-Fisher)
    z=1.959963984540054
    g1=(z**3+z)/4; g2=(5*z**5+16*z**3+3*z)/96
    return z+g1/df+g2/df**2
def power(n1,n2,M=20000,d=1.5):
    c=tcrit(n1+n2-2); k=0
    for _ in range(M):
        x=[random.gauss(0,1) for _ in range(n1)]; y=[random.gauss(d,3) for _ in range(n2)]
        mx=sum(x)/n1; my=sum(y)/n2
        ss=sum((v-mx)**2 for v in x)+sum((v-my)**2 for v in y)
        sp=ss/(n1+n2-2); t=(my-mx)/math.sqrt(sp*(1/n1+1/n2))
        k+= abs(t)>c
    return k/M
for a in [(20,20),(15,25),(10,30)]: print(a, power(*a))
