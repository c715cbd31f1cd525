"""Numerical kernels below the screw layer: compiled SVDs of many small matrices.

Modules: ``small_svd`` (the batched decomposition and its backend choice), ``small_svd_kernels``
(the numba kernel, loaded only when compiled kernels are used), ``lapack_svd`` (NumPy's SVD
without its Python wrapper, for single small matrices).
"""
