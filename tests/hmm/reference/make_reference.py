#!/usr/bin/python3
"""Known answers for tests/hmm/reference_test.cpp from independent implementations.

Run once with Debian's python3-sklearn 1.2.1 and python3-scipy 1.10.1 (bookworm):
    /usr/bin/python3 tests/hmm/reference/make_reference.py > tests/hmm/reference/reference.txt
It writes gmm_data.csv (the EM data) beside itself and prints the numbers the test embeds.
"""
import os
import numpy as np
from scipy.stats import multivariate_normal
from sklearn.mixture import GaussianMixture

here = os.path.dirname(os.path.abspath(__file__))
np.set_printoptions(precision=17)

# 1. Density of a fixed 2-component 3D mixture (sklearn score_samples).
w = np.array([0.3, 0.7])
mu = np.array([[0.1, -0.2, 0.5], [1.0, 0.4, -0.3]])
cov = np.array([[[0.5, 0.1, 0.0], [0.1, 0.3, 0.05], [0.0, 0.05, 0.2]],
                [[0.2, -0.05, 0.02], [-0.05, 0.4, 0.0], [0.02, 0.0, 0.6]]])
g = GaussianMixture(n_components=2, covariance_type="full")
g.weights_, g.means_, g.covariances_ = w, mu, cov
g.precisions_cholesky_ = np.array([np.linalg.cholesky(np.linalg.inv(c)) for c in cov])
pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, -0.2], [3.0, -2.0, 4.0], [0.5, 0.1, 0.1]])
print("# 1. sklearn GaussianMixture.score_samples at the points")
for p, s in zip(pts, g.score_samples(pts)):
    print(f"density {p[0]} {p[1]} {p[2]} {s:.17g}")

# 2. EM from a fixed start on fixed data (sklearn GaussianMixture.fit).
rng = np.random.RandomState(0)
a = rng.multivariate_normal([0.0, 0.0], [[1.0, 0.3], [0.3, 0.5]], size=150)
b = rng.multivariate_normal([3.0, 1.0], [[0.4, -0.1], [-0.1, 0.8]], size=100)
x = np.vstack([a, b])
np.savetxt(os.path.join(here, "gmm_data.csv"), x, delimiter=",", fmt="%.17g")
init_w = np.array([0.5, 0.5])
init_mu = np.array([[-0.5, 0.5], [2.0, 0.0]])
init_cov = np.array([np.eye(2), np.eye(2)])
em = GaussianMixture(n_components=2, covariance_type="full", weights_init=init_w,
                     means_init=init_mu, precisions_init=np.array([np.linalg.inv(c) for c in init_cov]),
                     reg_covar=1e-12, tol=1e-14, max_iter=1000)
em.fit(x)
print("# 2. sklearn GaussianMixture.fit from weights (0.5, 0.5), means (-0.5, 0.5), (2, 0), identity covariances")
print("em_converged", em.converged_, "iterations", em.n_iter_)
for k in range(2):
    print(f"em_weight {k} {em.weights_[k]:.17g}")
    print(f"em_mean {k} {em.means_[k][0]:.17g} {em.means_[k][1]:.17g}")
    c = em.covariances_[k]
    print(f"em_cov {k} {c[0,0]:.17g} {c[0,1]:.17g} {c[1,1]:.17g}")
print(f"em_mean_log_likelihood {em.score(x):.17g}")

# 3. HMM likelihood by the matrix-product formula p(O) = pi' B1 A B2 ... A BT 1 with scipy
#    densities (a different algorithm from the log-space forward recursion under test).
pi = np.array([0.6, 0.3, 0.1])
A = np.array([[0.7, 0.2, 0.1], [0.1, 0.8, 0.1], [0.25, 0.25, 0.5]])
means = [np.array([0.0, 0.0]), np.array([2.0, 1.0]), np.array([-1.0, 3.0])]
covs = [np.array([[1.0, 0.2], [0.2, 0.5]]), np.array([[0.3, 0.0], [0.0, 0.3]]),
        np.array([[0.8, -0.3], [-0.3, 0.6]])]
obs = np.array([[0.1 * t - 0.5, np.sin(0.7 * t) * 1.5 + 0.8] for t in range(20)])
alpha_log = 0.0
v = pi.copy()
for t, o in enumerate(obs):
    b = np.array([multivariate_normal(m, c).pdf(o) for m, c in zip(means, covs)])
    v = (v if t == 0 else v @ A) * b
    s = v.sum()
    alpha_log += np.log(s)
    v /= s
print("# 3. HMM log-likelihood, observations o_t = (0.1 t - 0.5, 1.5 sin(0.7 t) + 0.8), t = 0..19")
print(f"hmm_log_likelihood {alpha_log:.17g}")
