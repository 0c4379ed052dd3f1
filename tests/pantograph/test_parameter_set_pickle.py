"""A pantograph parameter set survives pickling (report figures are built in worker processes)."""

import pickle
import types

from workbench.pantograph import load_parameters


def test_parameters_pickle_with_values_info_and_read_only_mappings():
    p = load_parameters().replace(lower_arm_length=1.7)
    q = pickle.loads(pickle.dumps(p))
    assert q == p and q.lower_arm_length == 1.7 and q.info["lower_arm_length"].provenance == "user"
    assert isinstance(q.values, types.MappingProxyType) and isinstance(q.info, types.MappingProxyType)
