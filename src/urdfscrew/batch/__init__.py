"""The batched engine: mobility and singularity indices of many configurations at once.

Modules: ``plan`` (:class:`BatchPlan`: the analysis of N assembled configurations, decided by the
same rules as one), ``direct_decision`` (the DKS decision both paths share),
``kinematics_kernels`` and ``kinematics_kernels_numba`` (the compiled gather), ``batch_result``
(the arrays of a batch).
"""

from .batch_result import BatchResult
from .plan import BatchPlan, analyse_batch

__all__ = ["BatchPlan", "BatchResult", "analyse_batch"]
