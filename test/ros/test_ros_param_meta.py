"""The ROS descriptors generated from the config fields' metadata (no DDS: they are messages)."""

from uge_mpc_ros.ros import params
from uge_mpc_ros.ros.params import descriptor, param_specs


def test_descriptors_carry_ranges_choices_and_read_only():
    by_name = params.SPEC_BY_NAME
    d = descriptor(by_name["vehicle.v_max"])
    assert (d.floating_point_range[0].from_value, d.floating_point_range[0].to_value) == (0.01, 20.0)
    d = descriptor(by_name["uge.iterations"])
    assert (d.integer_range[0].from_value, d.integer_range[0].to_value) == (0, 100)
    assert descriptor(by_name["method"]).additional_constraints == "one of: mppi, log_mppi, mog_mppi, svmpc, uge"
    assert descriptor(by_name["cost.goal_distance"]).additional_constraints == "one of: euclidean, geodesic"
    assert descriptor(by_name["uge.selection"]).additional_constraints.endswith("euclidean, hellinger_sum")
    assert [s.name for s in param_specs() if descriptor(s).read_only] == ["autostart", "threads", "base_frame"]
    assert by_name["noise_std_steer"].unit == "rad" and by_name["control_rate"].unit == "Hz"


def test_a_registered_method_gets_descriptors(monkeypatch):
    from dataclasses import dataclass, field

    from uge_mpc_ros.controllers import REGISTRY, Method, Mppi, MppiConfig
    from uge_mpc_ros.param_meta import param

    @dataclass(frozen=True)
    class KnobConfig(MppiConfig):
        knob: int = field(default=3, metadata=param("a knob", range=(1, 7)))

    class Knob(Mppi):
        name = "knob"
        config_type = KnobConfig

    monkeypatch.setitem(REGISTRY, "knob", Method(Knob))
    by_name = {s.name: s for s in param_specs()}
    d = descriptor(by_name["knob.knob"])
    assert (d.integer_range[0].from_value, d.integer_range[0].to_value, d.description) == (1, 7, "knob: a knob")
    assert descriptor(by_name["method"]).additional_constraints.endswith(", uge, knob")
