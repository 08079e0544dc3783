# Closed-loop poles of L = K e^(-sT)/s: s + K e^(-sT) = 0, i.e. s = W_k(-K T)/T (Lambert W,
# every branch k); K = 0.77, T = 0.5. Printed: the branches k = 0, -1, 1, -2 (mpmath.lambertw).
import mpmath as mp
mp.mp.dps = 30
K, T = mp.mpf('0.77'), mp.mpf('0.5')
for k in (0, -1, 1, -2, 2):
    s = mp.lambertw(-K*T, k)/T
    print(k, mp.nstr(s.real, 20), mp.nstr(s.imag, 20))
