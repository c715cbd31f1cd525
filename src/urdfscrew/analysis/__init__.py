"""The analysis at one configuration: mobility, actuation and singularities (seed §4).

Modules: ``mechanism_analysis`` (:func:`analyse`, the whole report), ``mobility`` (limb and
platform systems, DOF and type, Grübler–Kutzbach), ``actuation`` (elimination screws and
Jacobians), ``singularities`` (IKS, DKS, CS), ``linkage`` (mechanisms without a platform),
``finite_motion`` (which first-order freedoms are finite), ``many`` (:func:`analyse_many`: N
configurations at once, on the batched engine).
"""

from .many import analyse_many
from .mechanism_analysis import Analysis, analyse
from .mobility import LimbMobility, MobilityResult, grubler_kutzbach, platform_mobility
from .singularities import Singularity

__all__ = [
    "Analysis",
    "LimbMobility",
    "MobilityResult",
    "Singularity",
    "analyse",
    "analyse_many",
    "grubler_kutzbach",
    "platform_mobility",
]
