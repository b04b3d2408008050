// Tests of the C# binding, compiled with mcs and run with mono (no test framework
// needed): each [Test]-named method runs, failures are counted, exit code 1 on any.
// Needs libfacetrack on the loader path (tests/bindings/run_csharp_tests.sh sets it).
using System;
using System.Collections.Generic;
using System.Reflection;
using System.Runtime.InteropServices;
using System.Threading;
using Facetrack;

static class Tests
{
    static void Assert(bool ok, string what)
    {
        if (!ok) throw new Exception("assertion failed: " + what);
    }

    static FacetrackException Throws(Action a)
    {
        try { a(); }
        catch (FacetrackException e) { return e; }
        throw new Exception("expected a FacetrackException");
    }

    static byte[] GrayImage(int w, int h)
    {
        var img = new byte[w * h];
        for (int i = 0; i < img.Length; i++) img[i] = (byte)(i * 7);
        return img;
    }

    public static void Test_load_check_accepts_the_built_library()
    {
        Native.EnsureCompatible();
        Assert(Native.Incompatibility(Native.StructIds) == null, "no incompatibility");
        Assert(Native.LibraryVersion == NativeMethods.FT_VERSION_MAJOR + "." + NativeMethods.FT_VERSION_MINOR + "." +
               NativeMethods.FT_VERSION_PATCH, "version " + Native.LibraryVersion);
    }

    public static void Test_load_check_refuses_a_struct_size_mismatch()
    {
        var wrong = new[] { new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_STATE, typeof(ft_frame)) };
        string problem = Native.Incompatibility(wrong);
        Assert(problem != null && problem.Contains("ft_frame") && problem.Contains("bytes"), "message: " + problem);
    }

    public static void Test_every_struct_id_is_checked_and_sizes_match()
    {
        Assert(Native.StructIds.Length == NativeMethods.FT_STRUCT_COUNT, "one entry per ft_struct_id");
        foreach (var id in Native.StructIds)
            Assert((ulong)NativeMethods.ft_struct_size(id.Key) == (ulong)Marshal.SizeOf(id.Value), id.Value.Name);
        Assert((ulong)NativeMethods.ft_struct_size(NativeMethods.FT_STRUCT_COUNT) == 0, "unknown id gives 0");
    }

    public static void Test_au_names_follow_the_enum()
    {
        foreach (AnimationUnit u in Enum.GetValues(typeof(AnimationUnit)))
        {
            string snake = System.Text.RegularExpressions.Regex.Replace(u.ToString(), "(?<!^)([A-Z])", "_$1").ToLowerInvariant();
            Assert(FaceState.AuName(u) == snake, u + " -> " + FaceState.AuName(u));
        }
    }

    public static void Test_push_gray_frames_publishes_states()
    {
        using (var t = new Tracker())
        {
            byte[] img = GrayImage(64, 48);
            t.Push(img, 64, 48, PixelFormat.Gray8, 0, 1000);
            t.Push(img, 64, 48, PixelFormat.Gray8, 0, 2000);
            FaceState s = t.GetState();
            Assert(s.FrameIndex == 2, "frame index " + s.FrameIndex);
            Assert(s.TimestampUs == 2000, "timestamp " + s.TimestampUs);
            Assert(s.Landmarks.Length == 2 * NativeMethods.FT_LANDMARK_COUNT, "landmark array");
            Assert(s.LandmarkVisible.Length == NativeMethods.FT_LANDMARK_COUNT, "visibility array");
            foreach (byte v in s.LandmarkVisible) Assert(v == 0, "no face found, so no point is seen");
            Assert(s.Au.Length == NativeMethods.FT_AU_COUNT, "au array");
            Assert(t.GetStats().frames_processed == 2, "stats");
        }
    }

    public static void Test_push_with_padded_stride_and_bgr()
    {
        using (var t = new Tracker())
        {
            int w = 40, h = 30, stride = w * 3 + 8;
            t.Push(new byte[stride * h], w, h, PixelFormat.Bgr24, stride);
            Assert(t.GetState().FrameIndex == 1, "one frame");
        }
    }

    public static void Test_short_buffer_is_refused_before_the_library_reads_it()
    {
        using (var t = new Tracker())
        {
            var e = Throws(() => t.Push(new byte[100], 64, 48, PixelFormat.Gray8));
            Assert(e.Status == NativeMethods.FT_ERR_INVALID_ARGUMENT && e.Message.Contains("needs"), e.Message);
            Assert(t.GetState().FrameIndex == 0, "nothing processed");
        }
    }

    public static void Test_library_errors_carry_status_and_message()
    {
        using (var t = new Tracker())
        {
            var e = Throws(() => t.Push(new byte[64], 5, 4, PixelFormat.Yuyv, 10));
            Assert(e.Status == NativeMethods.FT_ERR_BAD_DIMENSIONS, "status " + e.Status);
            Assert(e.Message.Length > 0, "message");
        }
        var c = new TrackerConfig();
        c.InterpupillaryMm = 5;
        var e2 = Throws(() => new Tracker(c).Dispose());
        Assert(e2.Status == NativeMethods.FT_ERR_INVALID_ARGUMENT && e2.Message.Contains("interpupillary_mm"), e2.Message);
    }

    public static void Test_blendshape_names_and_senders()
    {
        Assert(Tracker.BlendshapeName(NativeMethods.FT_BS_JAW_OPEN) == "jawOpen", "jawOpen name");
        Assert(Tracker.BlendshapeName(NativeMethods.FT_BLENDSHAPE_COUNT - 1) == "tongueOut", "tongueOut name");
        using (var t = new Tracker())
        {
            var b = t.GetBlendshapes();
            Assert(b.valid == 0 && b.values.Length == NativeMethods.FT_BLENDSHAPE_COUNT, "no face yet");
            var e = Throws(() => t.AddSender("vmc://127.0.0.1:0"));
            Assert(e.Status == NativeMethods.FT_ERR_INVALID_ARGUMENT && e.Message.Contains("1..65535"), e.Message);
            int id = t.AddSender("opentrack://127.0.0.1:4242", 30);
            var info = t.GetSenderInfo(id);
            Assert(info.protocol == NativeMethods.FT_SENDER_OPENTRACK, "protocol " + info.protocol);
            t.RemoveSender(id);
            var e2 = Throws(() => t.GetSenderInfo(id));
            Assert(e2.Status == NativeMethods.FT_ERR_NOT_FOUND, "removed sender: " + e2.Status);
        }
    }

    public static void Test_state_callback_runs_per_frame()
    {
        using (var t = new Tracker())
        {
            var seen = new List<ulong>();
            t.SetStateCallback(s => { lock (seen) seen.Add(s.FrameIndex); });
            byte[] img = GrayImage(32, 32);
            for (int i = 0; i < 3; i++) t.Push(img, 32, 32, PixelFormat.Gray8);
            t.SetStateCallback(null);
            t.Push(img, 32, 32, PixelFormat.Gray8);
            lock (seen) Assert(seen.Count == 3 && seen[0] == 1 && seen[2] == 3, "callbacks: " + seen.Count);
        }
    }

    public static void Test_get_state_from_another_thread_while_pushing()
    {
        using (var t = new Tracker())
        {
            bool stop = false;
            ulong last = 0;
            bool monotonic = true;
            var reader = new Thread(() =>
            {
                while (!Volatile.Read(ref stop))
                {
                    ulong f = t.GetState().FrameIndex;
                    if (f < last) monotonic = false;
                    last = f;
                }
            });
            reader.Start();
            byte[] img = GrayImage(64, 48);
            for (int i = 0; i < 200; i++) t.Push(img, 64, 48, PixelFormat.Gray8);
            Volatile.Write(ref stop, true);
            reader.Join();
            Assert(monotonic, "frame index never went back");
        }
    }

    public static void Test_push_landmarks_validates_its_input()
    {
        using (var t = new Tracker())
        {
            var e = Throws(() => t.PushLandmarks(new float[10], 640, 480));
            Assert(e.Status == NativeMethods.FT_ERR_INVALID_ARGUMENT, "length checked");
            var e2 = Throws(() => t.PushLandmarks(new float[136], 0, 480));
            Assert(e2.Status == NativeMethods.FT_ERR_BAD_DIMENSIONS, "image size checked: " + e2.Status);
        }
    }

    // A 300-W .pts file (1-based) as 0-based x0, y0, x1, y1, ...
    static float[] ReadPts(string path)
    {
        string text = System.IO.File.ReadAllText(path);
        int open = text.IndexOf('{'), close = text.IndexOf('}');
        string[] tokens = text.Substring(open + 1, close - open - 1).Split(
            new[] { ' ', '\n', '\r', '\t' }, StringSplitOptions.RemoveEmptyEntries);
        var xy = new float[tokens.Length];
        for (int i = 0; i < tokens.Length; i++)
            xy[i] = float.Parse(tokens[i], System.Globalization.CultureInfo.InvariantCulture) - 1;
        return xy;
    }

    public static void Test_push_landmarks_takes_the_jaw_convention()
    {
        float[] xy = ReadPts(Environment.GetEnvironmentVariable("FT_FACE_PTS"));
        var yaw = new float[2];
        foreach (JawConvention jaw in new[] { JawConvention.Outline, JawConvention.Surface })
        {
            using (var t = new Tracker())
            {
                for (int i = 0; i < 10; i++) t.PushLandmarks(xy, 448, 448, (i + 1) * 40000, jaw);
                FaceState s = t.GetState();
                Assert(s.IsTracking, "tracking with jaw " + jaw);
                yaw[(int)jaw] = s.Yaw;
            }
        }
        Assert(yaw[0] != yaw[1], "the jaw is weighed otherwise: " + yaw[0] + " " + yaw[1]);
        using (var t = new Tracker())
        {
            var e = Throws(() => t.PushLandmarks(xy, 448, 448, 0, (JawConvention)7));
            Assert(e.Status == NativeMethods.FT_ERR_INVALID_ARGUMENT && e.Message.Contains("jaw_convention"),
                   "unknown convention refused: " + e.Message);
        }
    }

    public static void Test_push_landmarks_of_a_real_face_gives_a_tracked_pose()
    {
        string pts = Environment.GetEnvironmentVariable("FT_FACE_PTS");
        Assert(pts != null && System.IO.File.Exists(pts), "FT_FACE_PTS names a 300-W .pts file: " + pts);
        float[] xy = ReadPts(pts);
        Assert(xy.Length == 136, "68 points");
        using (var t = new Tracker())
        {
            for (int i = 0; i < 10; i++) t.PushLandmarks(xy, 448, 448, (i + 1) * 40000);
            FaceState s = t.GetState();
            Assert(s.IsTracking && s.FrameIndex == 10, "tracking after 10 frames: " + s.Tracking);
            foreach (float a in new[] { s.Yaw, s.Pitch, s.Roll })
                Assert(!float.IsNaN(a) && Math.Abs(a) < 45, "near-frontal angle " + a);
            float q = 0;
            foreach (float c in s.Quaternion) q += c * c;
            Assert(Math.Abs(q - 1) < 1e-4, "unit quaternion");
            Assert(s.TranslationMm[2] > 0, "in front of the camera");
            Assert(s.RotationStdDeg[0] > 0, "uncertainty reported");
        }
    }

    public static void Test_a_wink_shows_in_the_eye_events()
    {
        string pts = Environment.GetEnvironmentVariable("FT_FACE_PTS");
        Assert(pts != null && System.IO.File.Exists(pts), "FT_FACE_PTS names a 300-W .pts file: " + pts);
        float[] open = ReadPts(pts);
        float[] shut = (float[])open.Clone();
        foreach (var pair in new[] { new[] { 43, 47 }, new[] { 44, 46 } })  // the subject's left upper lid onto the lower
        {
            shut[2 * pair[0]] = open[2 * pair[1]];
            shut[2 * pair[0] + 1] = open[2 * pair[1] + 1];
        }
        using (var t = new Tracker())
        {
            for (int i = 0; i < 10; i++) t.PushLandmarks(open, 448, 448, (i + 1) * 40000);
            t.PushLandmarks(shut, 448, 448, 11 * 40000);
            FaceState s = t.GetState();
            Assert(s.EyeClosedNow[0] && !s.EyeClosedNow[1], "a left wink: left closed, right open");
            Assert(s.Au[(int)AnimationUnit.LeftEyeClosed] >= FaceState.EyeClosedAt, "left closure at the threshold");
            Assert(s.LastClosureStartUs[0] == 11 * 40000, "closure start");
            t.PushLandmarks(open, 448, 448, 12 * 40000);
            s = t.GetState();
            Assert(!s.EyeClosedNow[0] && s.BlinkCount[0] == 1 && s.BlinkCount[1] == 0, "one closure counted");
            Assert(Math.Abs(s.LastClosureMs[0] - 40.0f) < 1e-3, "its length " + s.LastClosureMs[0]);
        }
    }

    public static void Test_camera_on_a_missing_device_fails_cleanly()
    {
        using (var t = new Tracker())
        {
            var e = Throws(() => t.OpenCamera("/dev/facetrack-no-such-camera"));
            Assert(e.Status == NativeMethods.FT_ERR_NOT_FOUND || e.Status == NativeMethods.FT_ERR_UNSUPPORTED,
                   "status " + e.Status + ": " + e.Message);
            var e2 = Throws(() => t.CloseCamera());
            Assert(e2.Status == NativeMethods.FT_ERR_WRONG_STATE || e2.Status == NativeMethods.FT_ERR_UNSUPPORTED,
                   "close without open: " + e2.Status);
        }
    }

    public static void Test_poll_mouse_follows_states()
    {
        FacetrackException unsupported = null;
        HeadMouse mouse = null;
        try
        {
            mouse = new HeadMouse(null, HeadMouse.DefaultConfig());
        }
        catch (FacetrackException e)
        {
            unsupported = e;
        }
        if (unsupported != null)
        {
            Assert(unsupported.Status == NativeMethods.FT_ERR_UNSUPPORTED, unsupported.Message);
            Console.WriteLine("    (head mouse not in this library build: " + unsupported.Message + ")");
            return;
        }
        using (mouse)
        {
            var s = new ft_state();
            s.struct_size = (uint)Marshal.SizeOf(typeof(ft_state));
            s.tracking = NativeMethods.FT_TRACKING_NONE;
            ft_mouse_event ev = mouse.Update(new FaceState(s));
            Assert(ev.frozen == 1 && ev.dx == 0 && ev.dy == 0, "no face: pointer frozen");
        }
    }

    public static void Test_hid_mouse_on_a_missing_device_names_the_problem()
    {
        ft_mouse_config c = HeadMouse.DefaultConfig();
        c.sink = NativeMethods.FT_MOUSE_SINK_HID;
        var e = Throws(() => new HeadMouse(null, c, "/dev/facetrack-no-such-hidraw").Dispose());
        Assert(e.Status == NativeMethods.FT_ERR_NOT_FOUND || e.Status == NativeMethods.FT_ERR_PERMISSION ||
               e.Status == NativeMethods.FT_ERR_DEVICE, "status " + e.Status);
        Assert(e.Message.Length > 0, "message");
    }

    public static void Test_disposed_tracker_refuses_calls()
    {
        var t = new Tracker();
        t.Dispose();
        t.Dispose();
        bool threw = false;
        try { t.GetState(); }
        catch (ObjectDisposedException) { threw = true; }
        Assert(threw, "ObjectDisposedException after Dispose");
    }

    static int Main()
    {
        int failed = 0, run = 0;
        foreach (MethodInfo m in typeof(Tests).GetMethods(BindingFlags.Public | BindingFlags.Static))
        {
            if (!m.Name.StartsWith("Test_")) continue;
            run++;
            try
            {
                m.Invoke(null, null);
                Console.WriteLine("ok   " + m.Name);
            }
            catch (TargetInvocationException e)
            {
                failed++;
                Console.WriteLine("FAIL " + m.Name + ": " + e.InnerException);
            }
        }
        Console.WriteLine(run - failed + "/" + run + " passed");
        return failed == 0 && run > 0 ? 0 : 1;
    }
}
