// The friendly layer: Tracker (IDisposable over a TrackerHandle), FaceState with
// named animation units, and the enums, on top of NativeMethods.
//
// Thread safety (the C ABI's rule 6): Push/PushLandmarks/Reset/camera calls from
// one thread at a time; GetState and GetStats from any thread at any time. A state
// callback runs on the library's processing thread, never on Unity's main thread.
using System;
using System.Runtime.InteropServices;

namespace Facetrack
{
    public enum PixelFormat
    {
        Gray8 = NativeMethods.FT_PIXEL_GRAY8,
        Rgb24 = NativeMethods.FT_PIXEL_RGB24,
        Bgr24 = NativeMethods.FT_PIXEL_BGR24,
        Rgba32 = NativeMethods.FT_PIXEL_RGBA32,
        Bgra32 = NativeMethods.FT_PIXEL_BGRA32,
        Yuyv = NativeMethods.FT_PIXEL_YUYV,
        Nv12 = NativeMethods.FT_PIXEL_NV12,
        I420 = NativeMethods.FT_PIXEL_I420,
    }

    // Where a landmark source puts the jaw (points 0-16): facetrack.h's ft_jaw_convention.
    public enum JawConvention
    {
        Outline = NativeMethods.FT_JAW_OUTLINE,  // the visible outline (300-W, dlib)
        Surface = NativeMethods.FT_JAW_SURFACE,  // a fitted 3D face's points (AFLW2000-3D, 300W-LP)
    }

    public enum Tracking
    {
        None = NativeMethods.FT_TRACKING_NONE,
        Searching = NativeMethods.FT_TRACKING_SEARCHING,
        Tracking = NativeMethods.FT_TRACKING_TRACKING,
    }

    public enum CameraStatus
    {
        None = NativeMethods.FT_CAMERA_NONE,
        Streaming = NativeMethods.FT_CAMERA_STREAMING,
        Reconnecting = NativeMethods.FT_CAMERA_RECONNECTING,
    }

    /// <summary>Indices into FaceState.Au (FT_AU_* in the header).</summary>
    public enum AnimationUnit
    {
        UpperLipRaiser = NativeMethods.FT_AU_UPPER_LIP_RAISER,
        JawDrop = NativeMethods.FT_AU_JAW_DROP,
        LipStretcher = NativeMethods.FT_AU_LIP_STRETCHER,
        BrowLowerer = NativeMethods.FT_AU_BROW_LOWERER,
        LipCornerDepressor = NativeMethods.FT_AU_LIP_CORNER_DEPRESSOR,
        OuterBrowRaiser = NativeMethods.FT_AU_OUTER_BROW_RAISER,
        EyesClosed = NativeMethods.FT_AU_EYES_CLOSED,
        LidTightener = NativeMethods.FT_AU_LID_TIGHTENER,
        NoseWrinkler = NativeMethods.FT_AU_NOSE_WRINKLER,
        LipPresser = NativeMethods.FT_AU_LIP_PRESSER,
        UpperLidRaiser = NativeMethods.FT_AU_UPPER_LID_RAISER,
        LeftEyeClosed = NativeMethods.FT_AU_LEFT_EYE_CLOSED,
        RightEyeClosed = NativeMethods.FT_AU_RIGHT_EYE_CLOSED,
    }

    /// <summary>One published tracker state. Raw is the ft_state itself; the properties
    /// name its parts. Pose and AU values are zero unless IsTracking.</summary>
    public sealed class FaceState
    {
        public readonly ft_state Raw;

        public FaceState(ft_state raw) { Raw = raw; }

        public ulong FrameIndex { get { return Raw.frame_index; } }
        public long TimestampUs { get { return Raw.timestamp_us; } }
        public Tracking Tracking { get { return (Tracking)Raw.tracking; } }
        public bool IsTracking { get { return Raw.tracking == NativeMethods.FT_TRACKING_TRACKING; } }
        public float Confidence { get { return Raw.confidence; } }

        public float Yaw { get { return Raw.rotation_deg[0]; } }
        public float Pitch { get { return Raw.rotation_deg[1]; } }
        public float Roll { get { return Raw.rotation_deg[2]; } }
        /// <summary>w, x, y, z.</summary>
        public float[] Quaternion { get { return Raw.quaternion; } }
        public float[] TranslationMm { get { return Raw.translation_mm; } }
        public float[] RotationStdDeg { get { return Raw.rotation_std_deg; } }
        public float[] TranslationStdMm { get { return Raw.translation_std_mm; } }

        public float[] Au { get { return Raw.au; } }
        public float[] AuStd { get { return Raw.au_std; } }
        public float this[AnimationUnit unit] { get { return Raw.au[(int)unit]; } }
        public float UpperLipRaiser { get { return this[AnimationUnit.UpperLipRaiser]; } }
        public float JawDrop { get { return this[AnimationUnit.JawDrop]; } }
        public float LipStretcher { get { return this[AnimationUnit.LipStretcher]; } }
        public float BrowLowerer { get { return this[AnimationUnit.BrowLowerer]; } }
        public float LipCornerDepressor { get { return this[AnimationUnit.LipCornerDepressor]; } }
        public float OuterBrowRaiser { get { return this[AnimationUnit.OuterBrowRaiser]; } }
        public float EyesClosed { get { return this[AnimationUnit.EyesClosed]; } }
        public float LidTightener { get { return this[AnimationUnit.LidTightener]; } }
        public float NoseWrinkler { get { return this[AnimationUnit.NoseWrinkler]; } }
        public float LipPresser { get { return this[AnimationUnit.LipPresser]; } }
        public float UpperLidRaiser { get { return this[AnimationUnit.UpperLidRaiser]; } }
        public float LeftEyeClosed { get { return this[AnimationUnit.LeftEyeClosed]; } }
        public float RightEyeClosed { get { return this[AnimationUnit.RightEyeClosed]; } }

        /// <summary>Eyelid opening of the subject's left and right eye, mm.</summary>
        public float[] EyelidMm { get { return Raw.eyelid_mm; } }
        public float MouthWidthMm { get { return Raw.mouth_width_mm; } }
        public float MouthHeightMm { get { return Raw.mouth_height_mm; } }
        /// <summary>68 points as x0, y0, x1, y1, ... in image pixels (iBUG order).</summary>
        public float[] Landmarks { get { return Raw.landmarks; } }
        /// <summary>x, y, width, height in pixels.</summary>
        public float[] FaceBox { get { return Raw.face_box; } }
        public bool ShapeRegistered { get { return Raw.shape_registered != 0; } }
        public bool Detected { get { return Raw.detected != 0; } }
        public long LatencyUs { get { return Raw.latency_us; } }
        public CameraStatus CameraStatus { get { return (CameraStatus)Raw.camera_status; } }
        /// <summary>Per eye (subject's left, right): closed on this frame (closure at least EyeClosedAt).</summary>
        public bool[] EyeClosedNow { get { return new[] { Raw.eye_closed_now[0] != 0, Raw.eye_closed_now[1] != 0 }; } }
        /// <summary>Per eye: closures completed since the tracker started.</summary>
        public uint[] BlinkCount { get { return Raw.blink_count; } }
        /// <summary>Per eye: timestamp of the current or last closure's first frame, us; 0 = none yet.</summary>
        public long[] LastClosureStartUs { get { return Raw.last_closure_start_us; } }
        /// <summary>Per eye: that closure's length, ms (so far while closed).</summary>
        public float[] LastClosureMs { get { return Raw.last_closure_ms; } }
        /// <summary>FT_EYE_CLOSED_AT: the closure at or above which an eye counts as closed.</summary>
        public const float EyeClosedAt = 0.6f;
        /// <summary>Per landmark (iBUG order): 1 = seen, 0 = hidden by the head turned away (or no face).</summary>
        public byte[] LandmarkVisible { get { return Raw.landmark_visible; } }

        /// <summary>The library's lowercase name of an AU ("jaw_drop", ...).</summary>
        public static string AuName(AnimationUnit unit)
        {
            return Native.Utf8(NativeMethods.ft_au_name((int)unit));
        }
    }

    /// <summary>Tracker settings: Raw holds ft_config with the library's defaults;
    /// change any field. The model paths are strings here (copied at create time).</summary>
    public sealed class TrackerConfig
    {
        public ft_config Raw;
        public string LandmarkModelPath, FaceModelPath, DetectorPath;

        public TrackerConfig()
        {
            Native.EnsureCompatible();
            Raw = new ft_config();
            NativeMethods.ft_config_init(ref Raw);
        }

        public float InterpupillaryMm { get { return Raw.interpupillary_mm; } set { Raw.interpupillary_mm = value; } }
        public float FocalLengthPx { get { return Raw.focal_length_px; } set { Raw.focal_length_px = value; } }
        public bool Async
        {
            get { return Raw.threading == NativeMethods.FT_THREADING_ASYNC; }
            set { Raw.threading = value ? NativeMethods.FT_THREADING_ASYNC : NativeMethods.FT_THREADING_SYNC; }
        }
        /// <summary>Landmark views per frame: 1 (default) or 2 (also the mirrored view, on every
        /// frame: about 0.25 ms more per frame for lower error and better-read eyelids).</summary>
        public int LandmarkViews { get { return Raw.landmark_views; } set { Raw.landmark_views = value; } }
    }

    /// <summary>Called from trampolines that IL2CPP (Unity) must compile as native
    /// callbacks; IL2CPP recognises the attribute by its name.</summary>
    [AttributeUsage(AttributeTargets.Method)]
    internal sealed class MonoPInvokeCallbackAttribute : Attribute
    {
        public MonoPInvokeCallbackAttribute(Type type) { }
    }

    /// <summary>One face tracker. Dispose it (or use `using`) to free the native tracker.</summary>
    public sealed class Tracker : IDisposable
    {
        readonly TrackerHandle handle;
        GCHandle callbackTarget;
        static readonly ft_state_callback StateTrampolineDelegate = StateTrampoline;

        public Tracker() : this(null) { }

        public Tracker(TrackerConfig config)
        {
            Native.EnsureCompatible();
            if (config == null) config = new TrackerConfig();
            ft_config raw = config.Raw;
            raw.landmark_model_path = Native.AllocUtf8(config.LandmarkModelPath);
            raw.face_model_path = Native.AllocUtf8(config.FaceModelPath);
            raw.detector_path = Native.AllocUtf8(config.DetectorPath);
            try
            {
                TrackerHandle h;
                FacetrackException.Check(NativeMethods.ft_create(ref raw, out h), null);
                handle = h;
            }
            finally
            {
                Native.FreeUtf8(raw.landmark_model_path);
                Native.FreeUtf8(raw.face_model_path);
                Native.FreeUtf8(raw.detector_path);
            }
        }

        /// <summary>The SafeHandle, for calls through NativeMethods.</summary>
        public TrackerHandle Handle { get { return handle; } }

        int Check(int status) { return FacetrackException.Check(status, handle); }

        /// <summary>Bytes an image of this layout occupies (all planes), as the library reads it.</summary>
        public static long FrameBytes(int width, int height, int stride, PixelFormat format)
        {
            long first = (long)stride * height;
            if (format == PixelFormat.Nv12) return first + first / 2;
            if (format == PixelFormat.I420) return first + 2 * (first / 4);
            return first;
        }

        /// <summary>Bytes per row of a packed image.</summary>
        public static int PackedStride(int width, PixelFormat format)
        {
            switch (format)
            {
                case PixelFormat.Rgb24: case PixelFormat.Bgr24: return width * 3;
                case PixelFormat.Rgba32: case PixelFormat.Bgra32: return width * 4;
                case PixelFormat.Yuyv: return width * 2;
                default: return width;
            }
        }

        /// <summary>Processes one image held in a byte array (stride 0 = packed rows).
        /// The array is pinned for the call only; nothing is copied.</summary>
        public void Push(byte[] data, int width, int height, PixelFormat format, int stride = 0,
                         long timestampUs = 0)
        {
            if (data == null) throw new ArgumentNullException("data");
            if (stride == 0) stride = PackedStride(width, format);
            long need = FrameBytes(width, height, stride, format);
            if (width > 0 && height > 0 && stride > 0 && data.Length < need)
                throw new FacetrackException(NativeMethods.FT_ERR_INVALID_ARGUMENT,
                    "frame data holds " + data.Length + " bytes, a " + width + "x" + height + " " + format +
                    " image with stride " + stride + " needs " + need);
            GCHandle pin = GCHandle.Alloc(data, GCHandleType.Pinned);
            try
            {
                Push(pin.AddrOfPinnedObject(), width, height, stride, format, timestampUs);
            }
            finally
            {
                pin.Free();
            }
        }

        /// <summary>Processes one image at `data` (borrowed for the call).</summary>
        public void Push(IntPtr data, int width, int height, int stride, PixelFormat format, long timestampUs = 0)
        {
            var frame = new ft_frame();
            NativeMethods.ft_frame_init(ref frame);
            frame.data = data;
            frame.width = width;
            frame.height = height;
            frame.stride = stride;
            frame.format = (int)format;
            frame.timestamp_us = timestampUs;
            Check(NativeMethods.ft_push_frame(handle, ref frame));
        }

        /// <summary>Runs the 3D kernel on 68 points from another detector: xy = x0, y0, x1, y1, ...
        /// (NaN = missing), in pixels of an imageWidth x imageHeight image; jaw: where that
        /// detector puts the jaw (points 0-16).</summary>
        public void PushLandmarks(float[] xy, int imageWidth, int imageHeight, long timestampUs = 0,
                                  JawConvention jaw = JawConvention.Outline)
        {
            if (xy == null) throw new ArgumentNullException("xy");
            if (xy.Length != 2 * NativeMethods.FT_LANDMARK_COUNT)
                throw new FacetrackException(NativeMethods.FT_ERR_INVALID_ARGUMENT,
                    "landmarks: " + xy.Length + " values, expected " + 2 * NativeMethods.FT_LANDMARK_COUNT);
            var lm = new ft_landmarks();
            NativeMethods.ft_landmarks_init(ref lm);
            Array.Copy(xy, lm.points, xy.Length);
            lm.image_width = imageWidth;
            lm.image_height = imageHeight;
            lm.timestamp_us = timestampUs;
            lm.jaw_convention = (int)jaw;
            Check(NativeMethods.ft_push_landmarks(handle, ref lm));
        }

        /// <summary>The newest published state. Any thread, any time.</summary>
        public FaceState GetState()
        {
            var s = new ft_state();
            GetState(ref s);
            return new FaceState(s);
        }

        /// <summary>Fills a caller-owned ft_state (sets its struct_size).</summary>
        public void GetState(ref ft_state state)
        {
            state.struct_size = (uint)Marshal.SizeOf(typeof(ft_state));
            Check(NativeMethods.ft_get_state(handle, ref state));
        }

        public ft_stats GetStats()
        {
            var s = new ft_stats();
            s.struct_size = (uint)Marshal.SizeOf(typeof(ft_stats));
            Check(NativeMethods.ft_get_stats(handle, ref s));
            return s;
        }

        /// <summary>The 52 ARKit blendshapes of the newest state (valid == 0 until the neutral is captured).</summary>
        public ft_blendshapes GetBlendshapes()
        {
            var b = new ft_blendshapes();
            b.struct_size = (uint)Marshal.SizeOf(typeof(ft_blendshapes));
            Check(NativeMethods.ft_get_blendshapes(handle, ref b));
            return b;
        }

        /// <summary>Apple's name of blendshape index i ("eyeBlinkLeft", ...).</summary>
        public static string BlendshapeName(int index) { return Native.Utf8(NativeMethods.ft_blendshape_name(index)); }

        /// <summary>The next tracked frames become the user's neutral face.</summary>
        public void CaptureNeutral() { Check(NativeMethods.ft_capture_neutral(handle)); }

        /// <summary>Streams every frame to url (vmc://, osf://, opentrack://HOST[:PORT]); returns the sender id.</summary>
        public int AddSender(string url, float maxRateHz = 60)
        {
            var c = new ft_sender_config();
            NativeMethods.ft_sender_config_init(ref c);
            c.max_rate_hz = maxRateHz;
            c.url = Native.AllocUtf8(url);
            try
            {
                int id;
                Check(NativeMethods.ft_sender_add(handle, ref c, out id));
                return id;
            }
            finally
            {
                Native.FreeUtf8(c.url);
            }
        }

        public void RemoveSender(int id) { Check(NativeMethods.ft_sender_remove(handle, id)); }

        public ft_sender_info GetSenderInfo(int id)
        {
            var i = new ft_sender_info();
            i.struct_size = (uint)Marshal.SizeOf(typeof(ft_sender_info));
            Check(NativeMethods.ft_sender_get_info(handle, id, ref i));
            return i;
        }

        public void Reset() { Check(NativeMethods.ft_reset(handle)); }

        public void ResetRegistration() { Check(NativeMethods.ft_reset_registration(handle)); }

        /// <summary>Opens a V4L2 camera and tracks from it on a library thread; read with GetState().</summary>
        public ft_camera_info OpenCamera(string device = null, int index = 0, int width = 640, int height = 480,
                                         int fps = 30)
        {
            var c = new ft_camera_config();
            Native.Optional("ft_camera_config_init", () => { NativeMethods.ft_camera_config_init(ref c); return 0; });
            c.index = index;
            c.width = width;
            c.height = height;
            c.fps = fps;
            c.device = Native.AllocUtf8(device);
            try
            {
                Check(Native.Optional("ft_camera_open", () => NativeMethods.ft_camera_open(handle, ref c)));
            }
            finally
            {
                Native.FreeUtf8(c.device);
            }
            return GetCameraInfo();
        }

        public void CloseCamera()
        {
            Check(Native.Optional("ft_camera_close", () => NativeMethods.ft_camera_close(handle)));
        }

        public ft_camera_info GetCameraInfo()
        {
            var info = new ft_camera_info();
            info.struct_size = (uint)Marshal.SizeOf(typeof(ft_camera_info));
            Check(Native.Optional("ft_camera_get_info", () => NativeMethods.ft_camera_get_info(handle, ref info)));
            return info;
        }

        /// <summary>Calls onState after every published state, on the processing thread
        /// (null removes it). Exceptions thrown by onState are swallowed: they cannot cross C.</summary>
        public void SetStateCallback(Action<FaceState> onState)
        {
            if (onState == null)
            {
                Check(NativeMethods.ft_set_state_callback(handle, null, IntPtr.Zero));
                if (callbackTarget.IsAllocated) callbackTarget.Free();
                return;
            }
            GCHandle target = GCHandle.Alloc(onState);
            try
            {
                Check(NativeMethods.ft_set_state_callback(handle, StateTrampolineDelegate, GCHandle.ToIntPtr(target)));
            }
            catch
            {
                target.Free();
                throw;
            }
            if (callbackTarget.IsAllocated) callbackTarget.Free();
            callbackTarget = target;
        }

        [MonoPInvokeCallback(typeof(ft_state_callback))]
        static void StateTrampoline(IntPtr state, IntPtr userData)
        {
            try
            {
                var onState = (Action<FaceState>)GCHandle.FromIntPtr(userData).Target;
                onState(new FaceState((ft_state)Marshal.PtrToStructure(state, typeof(ft_state))));
            }
            catch (Exception)
            {
                // Nothing may unwind into the library's thread.
            }
        }

        public void Dispose()
        {
            handle.Dispose();  // ft_destroy: no callback runs after it returns
            if (callbackTarget.IsAllocated) callbackTarget.Free();
        }
    }
}
