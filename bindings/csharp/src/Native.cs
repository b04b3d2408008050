// Native: load-time checks and marshalling helpers shared by the friendly classes.
//
// EnsureCompatible() runs once before the first handle is created: it refuses a
// library whose version or any public struct size differs from this binding
// (the binding and the header it mirrors are then out of sync, and every struct
// exchange would be wrong). Thread safety: any thread; the check runs once.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using System.Text;

namespace Facetrack
{
    public static class Native
    {
        static readonly object Gate = new object();
        static bool checkedOk;

        // Each ft_struct_id and the struct this binding declares for it.
        internal static readonly KeyValuePair<int, Type>[] StructIds =
        {
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_FRAME, typeof(ft_frame)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_CONFIG, typeof(ft_config)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_STATE, typeof(ft_state)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_LANDMARKS, typeof(ft_landmarks)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_STATS, typeof(ft_stats)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_CAMERA_CONFIG, typeof(ft_camera_config)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_CAMERA_INFO, typeof(ft_camera_info)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_MOUSE_CONFIG, typeof(ft_mouse_config)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_MOUSE_EVENT, typeof(ft_mouse_event)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_BLENDSHAPES, typeof(ft_blendshapes)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_SENDER_CONFIG, typeof(ft_sender_config)),
            new KeyValuePair<int, Type>(NativeMethods.FT_STRUCT_SENDER_INFO, typeof(ft_sender_info)),
        };

        /// <summary>Version of the loaded library as "major.minor.patch".</summary>
        public static string LibraryVersion
        {
            get
            {
                uint v = NativeMethods.ft_version();
                return (v >> 16) + "." + ((v >> 8) & 0xFF) + "." + (v & 0xFF);
            }
        }

        /// <summary>Throws FacetrackException(FT_ERR_UNSUPPORTED) when the loaded library does not
        /// match this binding: wrong version, missing ft_struct_size, or a struct size differs.</summary>
        public static void EnsureCompatible()
        {
            lock (Gate)
            {
                if (checkedOk) return;
                string problem = Incompatibility(StructIds);
                if (problem != null) throw new FacetrackException(NativeMethods.FT_ERR_UNSUPPORTED, problem);
                checkedOk = true;
            }
        }

        /// <summary>null when compatible, else what differs (the check behind EnsureCompatible).</summary>
        public static string Incompatibility(KeyValuePair<int, Type>[] structIds)
        {
            uint v;
            try
            {
                v = NativeMethods.ft_version();
            }
            catch (DllNotFoundException e)
            {
                return "facetrack: cannot load the native library 'facetrack' (" + e.Message + "); put " +
                       "libfacetrack.so / facetrack.dll / libfacetrack.dylib where the runtime finds it";
            }
            uint major = v >> 16, minor = (v >> 8) & 0xFF;
            if (major != NativeMethods.FT_VERSION_MAJOR || minor < NativeMethods.FT_VERSION_MINOR ||
                (major == 0 && minor != NativeMethods.FT_VERSION_MINOR))
                return "facetrack: the native library is version " + LibraryVersion + ", this binding needs " +
                       NativeMethods.FT_VERSION_MAJOR + "." + NativeMethods.FT_VERSION_MINOR + ".x";
            var wrong = new List<string>();
            foreach (var id in structIds)
            {
                ulong theirs;
                try
                {
                    theirs = (ulong)NativeMethods.ft_struct_size(id.Key);
                }
                catch (EntryPointNotFoundException)
                {
                    return "facetrack: the native library does not export ft_struct_size: it is older than " +
                           "this binding";
                }
                int ours = Marshal.SizeOf(id.Value);
                if (theirs != (ulong)ours)
                    wrong.Add(id.Value.Name + ": library " + theirs + " bytes, binding " + ours + " bytes");
            }
            if (wrong.Count > 0)
                return "facetrack: struct layouts differ between the native library and this binding " +
                       "(binding and header out of sync): " + string.Join("; ", wrong.ToArray());
            return null;
        }

        /// <summary>Runs a call into a function a library built without that stage may lack:
        /// a missing export becomes FacetrackException(FT_ERR_UNSUPPORTED) instead of a crash.</summary>
        internal static int Optional(string name, Func<int> call)
        {
            try
            {
                return call();
            }
            catch (EntryPointNotFoundException)
            {
                throw new FacetrackException(NativeMethods.FT_ERR_UNSUPPORTED,
                                             name + " is not exported by the loaded libfacetrack");
            }
        }

        /// <summary>NUL-terminated UTF-8 text owned by the library, copied; "" for NULL.</summary>
        public static string Utf8(IntPtr text)
        {
            if (text == IntPtr.Zero) return "";
            int length = 0;
            while (Marshal.ReadByte(text, length) != 0) length++;
            var bytes = new byte[length];
            Marshal.Copy(text, bytes, 0, length);
            return Encoding.UTF8.GetString(bytes);
        }

        /// <summary>A NUL-terminated UTF-8 copy in unmanaged memory (free with FreeUtf8); Zero for null.</summary>
        internal static IntPtr AllocUtf8(string s)
        {
            if (s == null) return IntPtr.Zero;
            byte[] bytes = Encoding.UTF8.GetBytes(s);
            IntPtr p = Marshal.AllocHGlobal(bytes.Length + 1);
            Marshal.Copy(bytes, 0, p, bytes.Length);
            Marshal.WriteByte(p, bytes.Length, 0);
            return p;
        }

        internal static void FreeUtf8(IntPtr p)
        {
            if (p != IntPtr.Zero) Marshal.FreeHGlobal(p);
        }
    }
}
