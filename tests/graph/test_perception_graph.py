"""The process-starting tests of test_perception.py (tests/unit/lc_perception/test_perception.py has the rest)."""
import pytest



@pytest.mark.graph
def test_perception_node_refuses_bad_clouds_and_tracks_survive():
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import PointCloud2

    from lc_common.cloud import decode
    from lc_common.contract import PERCEPTION_FIELDS
    from rosharness import NodeUnderTest, sensing_cloud

    h = NodeUnderTest("lc_perception.node", "-p", "input_sync:=latest")
    try:
        p_odom = h.publisher(Odometry, "/vehicle/odom")
        p_obj = h.publisher(PointCloud2, "/sensing/objects")
        out = h.collect(PointCloud2, "/perception/objects")
        h.wait_subscribed()
        t0 = h.node.get_clock().now().nanoseconds

        def target(hdr):  # a car at 20 m/s, consistent with the stamps
            return [(50.0 + 20.0 * ((hdr.stamp.sec * 10**9 + hdr.stamp.nanosec) - t0) * 1e-9, 1.85, 20.0)]

        def frame(**bad):
            od = Odometry(header=h.header(-0.005))
            od.pose.pose.position.y = 1.85
            p_odom.publish(od)
            h.spin(0.01)
            hdr = h.header()
            p_obj.publish(sensing_cloud(hdr, target(hdr), **bad))
            h.spin(0.05)

        for _ in range(6):
            frame()
        ids_before = {int(i) for i in decode(out[-1], PERCEPTION_FIELDS)["id"]}
        assert len(ids_before) == 1
        frame(nan=True)
        frame(drop_fields=3)
        empty = PointCloud2(header=h.header())              # no fields at all
        p_obj.publish(empty)
        h.spin(0.05)
        hdr = h.header(-5.0)
        back = sensing_cloud(hdr, target(hdr))                    # time jump backwards
        p_obj.publish(back)
        h.spin(0.1)
        for _ in range(3):
            frame()
        last = decode(out[-1], PERCEPTION_FIELDS)
        assert {int(i) for i in last["id"]} == ids_before   # the track survived, same id
        assert last["role"][0] == 1                           # vehicle a
        keys = h.diag_keys()
        assert "lc_perception: bad_objects" in keys
        assert any(k.startswith("lc_perception: out_of_order:objects") or k.startswith("lc_perception: stale")
                   for k in keys)
        assert h.proc.poll() is None
    finally:
        code = h.close()
    assert code == 0, h.output.decode()
