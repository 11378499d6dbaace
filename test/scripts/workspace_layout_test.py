#!/usr/bin/env python3
"""The workspace layout the Makefile builds: rosrun finds and runs the package's tools without
"find: File system loop detected" lines (a link from the workspace to the whole checkout
contained the workspace itself, and rosrun's `find -L` reported the loop on every call), and
the package directory rospack gives holds no build/ entry. Needs the workspace's setup.bash
sourced (make test does), no ROS master."""
import os
import subprocess
import unittest

import rospkg


class WorkspaceLayout(unittest.TestCase):
    def setUp(self):
        self.pkg = rospkg.RosPack().get_path("entropy_explorer")
        env = dict(os.environ)
        env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
        self.env = env

    def test_rosrun_prints_no_file_system_loop(self):
        world = os.path.join(self.pkg, "config", "worlds", "default.yaml")
        p = subprocess.run(["rosrun", "entropy_explorer", "validate_world", world],
                           env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=120)
        err = p.stderr.decode(errors="replace")
        self.assertEqual(p.returncode, 0, err)
        self.assertNotIn("File system loop", err)
        self.assertIn("default.yaml", p.stdout.decode(errors="replace") + err)

    def test_package_directory_does_not_contain_the_workspace(self):
        self.assertFalse(os.path.exists(os.path.join(self.pkg, "build")),
                         "%s/build exists: the workspace is inside the package again" % self.pkg)
        self.assertTrue(os.path.exists(os.path.join(self.pkg, "package.xml")))


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "workspace_layout", "__main__")
