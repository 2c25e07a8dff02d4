"""The built-in samplers: one `register` call each, with every fact of the sampler.

Claims are what `samplab audit` checks beyond the defaults (see `SamplerInfo`);
compiled forms are what the renderer's kernels draw (`samplers._source`). Poisson has
no form: compiled dart throwing from one seed per pattern (`samplers.families.poisson`), which
could carry a 'points' form. The screen samplers' forms are 'screen' layouts: the
image's draws, and patterns built from the pixels' coordinates.
"""

from __future__ import annotations

from .families.bluenoise import DITHERED_FORM, dithered
from .families.cmj import CMJ_FORM, cmj
from .families.faure import FAURE_FORM, faure
from .families.lattice import KRONECKER_FORM, LATTICE_FORM, fibonacci_index, kronecker, lattice
from .families.nqueens import NQUEENS_FORM, nqueens
from .families.oa import OA_FORM, OA_JITTERED_FORM, oa, oa_accepts, oa_jittered
from .families.owen import SOBOL_OWEN_FORM, sobol_owen
from .families.pmj import PMJ02_FORM, pmj02
from .families.poisson import poisson
from .families.qmc import HALTON_FORM, SOBOL_FORM, halton, sobol
from ._registry import register
from .families.stratified import (JITTERED_FORM, MULTIJITTER_FORM, NROOKS_FORM, UNIFORM_FORM, grid4d, jittered,
                          multijitter, nrooks, uniform)
from .families.zsobol import (ZSOBOL_FORM, ZSOBOL_JOINT_FORM, ZSOBOL_PLAIN_FORM, zsobol, zsobol_accepts,
                      zsobol_joint, zsobol_plain)

#: the built-in samplers' functions, public as ``samplers.<function>`` (`samplers`
#: imports them from here: a new built-in is its family module and its lines here)
__all__ = ["cmj", "dithered", "faure", "grid4d", "halton", "jittered", "kronecker", "lattice", "multijitter", "nqueens", "nrooks", "oa", "oa_jittered", "pmj02", "poisson", "sobol", "sobol_owen", "uniform", "zsobol", "zsobol_joint", "zsobol_plain"]

#: the sampler an exact reference's estimate draws, one pattern over every dimension
#: (`raytrace.reference` where no closed form exists): unbiased, and its error falls
#: fastest of the built-ins on the edges and smooth shading a scene has
REFERENCE_SAMPLER = "sobol-owen"

_NET = {"latin": "power-of-two", "t_value": 0, "progressive": True, "rmse_class": "net"}
_JITTERED = {"rmse_class": "stratified", "grid": "balanced"}
_SCREEN_NET = {"latin": "power-of-two", "t_value": 0, "randomization": "owen"}


def _not_two_or_three(n):
    return n not in (2, 3)


register("uniform", uniform, summary="independent uniform points", reference="-",
         compiled=UNIFORM_FORM, claims={"rmse_class": "white"})
register("jittered", jittered,
         summary="one point per cell of the most even grid (a x b, closest to square)",
         reference="Cook 1986", compiled=JITTERED_FORM, claims=_JITTERED)
register("nrooks", nrooks, summary="Latin hypercube: one point per 1/n interval in every dimension",
         reference="McKay, Beckman, Conover 1979; Shirley 1991", compiled=NROOKS_FORM,
         claims={"latin": True})
register("nqueens", nqueens, summary="N-rooks avoiding shared diagonals, every cell equally likely",
         reference="Shirley 1991 (lecture); Polya 1918", dims=(2,), compiled=NQUEENS_FORM,
         sizes=_not_two_or_three, claims={"latin": True})
register("multijitter", multijitter, summary="jittered and N-rooks at once, independently shuffled",
         reference="Chiu, Shirley, Wang 1994", dims=(2,), compiled=MULTIJITTER_FORM,
         claims={"latin": True, **_JITTERED})
register("cmj", cmj, summary="correlated multi-jittered, hashed permutations",
         reference="Kensler 2013", dims=(2,), compiled=CMJ_FORM,
         claims={"latin": True, "grid": "balanced"})
register("grid4d", grid4d, summary="full stratification in dim dimensions (16 = 2x2x2x2 in 4D)",
         reference="Cook 1986 (stratified in 4D)", default_dim=4, compiled=JITTERED_FORM,
         claims=_JITTERED)
register("sobol", sobol, summary="scrambled Sobol (linear matrix scramble + digital shift, scipy)",
         reference="Sobol' 1967; Matousek 1998", compiled=SOBOL_FORM,
         claims={**_NET, "randomization": "affine"})
register("sobol-owen", sobol_owen,
         summary="Sobol with hash-based nested uniform (Owen) scrambling",
         reference="Burley 2020; Vegdahl 2021; Owen 1995", compiled=SOBOL_OWEN_FORM,
         claims={**_NET, "randomization": "owen"})
register("pmj02", pmj02, summary="progressive multi-jittered (0,2): every 2^k prefix a (0,k,2)-net",
         reference="Christensen, Kensler, Kilpatrick 2018; Helmer et al. 2021", dims=(2,),
         compiled=PMJ02_FORM, claims={**_NET, "randomization": "owen"})
register("halton", halton, summary="scrambled Halton (random digit permutations, scipy)",
         reference="Halton 1960; Owen 2017", compiled=HALTON_FORM,
         claims={"rmse_class": "stratified"})
register("faure", faure, summary="scrambled Faure (0, s)-sequence in the smallest prime base "
         ">= dim (linear matrix scramble + digital shift); in 2D base 2, Sobol's first two",
         reference="Faure 1982; Matousek 1998",
         compiled=FAURE_FORM, claims={"rmse_class": "stratified"})
register("oa", oa, summary="orthogonal array (Bose, strength 2): every 2D projection s x s "
         "jittered, every 1D projection N-rooks; n = s^2, s a prime power",
         reference="Jarosz, Enayet, Kensler, Kilpatrick, Christensen 2019; Bose 1939",
         compiled=OA_FORM, sizes=oa_accepts,
         claims={"latin": True, "grid": "pairs", "rmse_class": "stratified"})
register("oa-jittered", oa_jittered, summary="orthogonal array, jittered variant: every 2D "
         "projection s x s jittered; n = s^2", reference="Jarosz et al. 2019",
         compiled=OA_JITTERED_FORM, sizes=oa_accepts,
         claims={"grid": "pairs", "rmse_class": "stratified"})
register("zsobol", zsobol, summary="Z-order Owen-scrambled Sobol over the screen: neighbouring "
         "pixels take neighbouring blocks, error as blue noise (render with strategy joint)",
         reference="Ahmed, Wonka 2020; pbrt-v4 ZSobolSampler", compiled=ZSOBOL_FORM, sizes=zsobol_accepts,
         claims=_SCREEN_NET, screen=True)
register("zsobol-joint", zsobol_joint, summary="Z-order Sobol from one sequence in all "
         "dimensions: a pixel's points a block of joint Sobol (render with strategy joint)",
         reference="Ahmed, Wonka 2020", compiled=ZSOBOL_JOINT_FORM, sizes=zsobol_accepts,
         claims=_SCREEN_NET, screen=True)
register("zsobol-plain", zsobol_plain, summary="Z-order Sobol in the plain order: pixel m takes "
         "block m of one Owen-scrambled Sobol sequence in all dimensions, no digit permutations "
         "(render with strategy joint)", reference="Ahmed, Wonka 2020 (without their permutation)",
         compiled=ZSOBOL_PLAIN_FORM, sizes=zsobol_accepts, claims=_SCREEN_NET, screen=True)
register("dithered", dithered, summary="one Owen-Sobol pattern per image, shifted per pixel by "
         "void-and-cluster blue-noise masks (render with strategy joint)",
         reference="Georgiev, Fajardo 2016; Ulichney 1993", compiled=DITHERED_FORM, screen=True)
register("lattice", lattice, summary="rank-1 lattice rule, randomly shifted: the Fibonacci "
         "lattice in 2D at Fibonacci n, else Cools-Kuo-Nuyens' embedded rule (n = 2^m)",
         reference="Korobov 1959; Sloan, Joe 1994; Cools, Kuo, Nuyens 2006; Cranley, Patterson 1976",
         compiled=LATTICE_FORM, sizes=lambda n: n <= 1 << 20 or fibonacci_index(n) is not None,
         claims={"lattice": "rules"})
register("kronecker", kronecker, summary="Kronecker sequence i alpha mod 1 (Roberts' R_d; the "
         "golden ratio in 1D), randomly shifted", reference="Weyl 1916; Roberts 2018",
         compiled=KRONECKER_FORM)
register("poisson", poisson, summary="Poisson-disk blue noise (Bridson's dart throwing, "
         "compiled), exactly n points", reference="Cook 1986; Bridson 2007", unbiased=False,
         serial=True)
